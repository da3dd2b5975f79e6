#pragma once
/// @file farm_io.hpp
/// Scenario file, JSON result, console table and figure of the farm analysis (`awefarm farm`).

#include <filesystem>
#include <string>

#include "awefarm/study/farm_study.hpp"

namespace awefarm::io {

/// Parses a farm scenario (TOML). Tables and keys (all optional, defaults = paper Sec. II/Fig. 1):
///   [site] air_density; [site.wind] kind = "cubic_mean"|"weibull"|"table", speed, k, A,
///   speeds, frequencies, height (measurement height [m], 0: the reference height);
///   [farm] packing_density, elevation_deg, wind_direction_deg;
///   [farm.layout] park_diameter, unit_count, unit_diameter, l_min;
///   [conventional] spacing_rotor_diameters.
/// @throws InputError for syntax errors, unknown keys, wrong types and invalid values.
study::FarmStudyInput parse_farm_scenario(const std::string& toml_text, const std::string& source);
study::FarmStudyInput load_farm_scenario(const std::filesystem::path& path);

/// farm.json: the result as JSON text (indented by 2, no trailing newline).
std::string farm_json(const study::FarmStudyResult& r);
/// A short human-readable table of the result.
std::string farm_summary(const study::FarmStudyResult& r);

}  // namespace awefarm::io
