#pragma once
/// @file aircraft_file.hpp
/// Aircraft data files (schema of data/aircraft/ap2.toml; docs/physics.md "Aircraft data file").
/// The parser lives in io (the layer that reads files); physics holds the built-in AP2 as a struct
/// (physics::ap2()), identical to what this parser reads from data/aircraft/ap2.toml.

#include <filesystem>
#include <string_view>

#include "awefarm/physics/params.hpp"

namespace awefarm::io {

/// Parses an aircraft data file and validates it (physics::AircraftParams::validate).
/// @param toml_text   file contents
/// @param source_name name used in syntax-error messages
/// @throws InputError ("aircraft.<table>.<key> = value: rule") for syntax errors, missing or
///   unknown keys, wrong types or invalid values.
physics::AircraftParams parse_aircraft_toml(std::string_view toml_text,
                                            std::string_view source_name = "aircraft");
/// Reads (io::read_input_file) and parses an aircraft data file.
/// @throws InputError if it cannot be read or is invalid.
physics::AircraftParams load_aircraft_toml(const std::filesystem::path& path);

}  // namespace awefarm::io
