#pragma once
/// @file result_check.hpp
/// The check of a result document before anything is drawn from it (`awefarm report`): its schema
/// and the type of every number a page shows, so that a damaged or foreign table.json,
/// pareto.json, study.json or powercurve.json is refused (exit 2, nothing rewritten) instead of
/// being rendered with made-up zeros.

#include <filesystem>
#include <nlohmann/json.hpp>

namespace awefarm::io {

/// Checks `doc`, read from `file`, by the file's name: table.json (schema awefarm.table/1),
/// pareto.json (awefarm.pareto/1), study.json (awefarm.study/1), powercurve.json
/// (awefarm.powercurve/1); other names are not checked. A number the writer always writes must be
/// a number; one it writes as null where there is no value (a point that did not converge) must be
/// a number or null; never a string.
/// @throws InputError(file, what is wrong, rule).
void check_result_document(const nlohmann::json& doc, const std::filesystem::path& file);

}  // namespace awefarm::io
