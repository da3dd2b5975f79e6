#pragma once
// The power curve's figures, drawn from its powercurve.json (docs/powercurve.md).
#include <nlohmann/json.hpp>
#include <string>

#include "awefarm/plot/figure.hpp"

namespace awefarm::plot {

/// The figures of a powercurve.json document: P̄ and PD against the wind speed; the resource
/// histogram (hours per bin) with the unit's energy per bin.
Figure powercurve_figure(const nlohmann::json& doc);
Figure resource_figure(const nlohmann::json& doc);

/// The coverage of the curve in one sentence (powercurve.json "coverage", docs/powercurve.md
/// "Coverage"): "annual energy is a LOWER BOUND: …" or "coverage: the curve spans …".
std::string coverage_sentence(const nlohmann::json& coverage);

}  // namespace awefarm::plot
