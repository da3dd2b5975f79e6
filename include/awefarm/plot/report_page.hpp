#pragma once
/// @file report_page.hpp
/// The interactive results page of `awefarm report` (docs/figures.md, "The results page"): the
/// data its script draws, computed here from the result files (one implementation of every
/// derived quantity, in C++), and the page itself, one self-contained HTML file with plotly.js
/// and the page's own script (src/plot/report.js) inlined.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace awefarm::plot {

/// What the page draws of one solution.json: the tree of nodes with their positions over the
/// cycle, the flight cylinder and its ellipse, the time-series panels (each with its traces per
/// kite or tether segment and its limits, imposed or not), the convergence of every homotopy
/// stage, the envelope and warnings (as recorded; absent in older folders) and the settings with
/// the non-default ones marked. `label` names it on the page.
/// @throws nlohmann::json::exception or InputError for a solution whose grid cannot be read.
nlohmann::json solution_page_data(const nlohmann::json& solution, const std::string& label);

/// The settings of a solution as rows {key, value, reference, differs}: every scenario key of
/// its "problem" against the problem it was derived from (the paper case of that name, else the
/// library defaults of docs/solve.md).
nlohmann::json settings_rows(const nlohmann::json& problem);

/// One Table I row's verdicts: per number (a, R, PD, P̄) ours, the paper's, the difference and
/// whether it lies within the tolerance docs/paper.md judges the table by (a within 0.03, the
/// others within 10 %), with the section of docs/paper.md that gives the reason for a number
/// outside it.
nlohmann::json table_verdicts(const nlohmann::json& row);

/// What the page draws of one farm.json: every unit's ground station, flight centre, ground
/// circle (diameter d) and flight ellipse (semi-axes d/2 and d/2 sin θe across its axis), and the
/// park's boundary. @throws nlohmann::json::exception for a document `awefarm farm` did not write.
nlohmann::json farm_page_data(const nlohmann::json& farm, const std::string& label);

/// plotly.min.js as installed: $AWEFARM_PLOTLY_JS if set, else the path CMake found at build time
/// (npm ci of scripts/setup.sh), else <binary>/../share/awefarm/plotly.min.js (cmake --install).
/// @throws std::runtime_error naming the places looked at if none holds it.
std::filesystem::path plotly_js_path();

/// The page: `body` (HTML) and `data` (page data, embedded as JSON) with plotly.js and the
/// page's script inlined, so that it opens from file:// without a network.
std::string interactive_page(const std::string& title, const std::string& body,
                             const nlohmann::json& data);

}  // namespace awefarm::plot
