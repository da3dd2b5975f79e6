#pragma once
/// @file report.hpp
/// `awefarm report DIR`: one self-contained HTML page from the results found in DIR, searched up
/// to two folder levels deep: solves and cases (solution.json), a finished table (table.json with
/// its case_*/solution.json), Pareto sweeps (pareto.json), power curves (powercurve.json), design
/// studies (study.json) and farms (farm.json). The page is interactive (plotly.js, inlined; the
/// data computed by report_page.hpp) and holds the print figures as inlined SVG
/// (docs/figures.md, "The results page").

#include <filesystem>
#include <string>
#include <vector>

namespace awefarm::plot {

struct ReportResult {
  std::filesystem::path html;                          ///< DIR/report.html
  std::vector<std::filesystem::path> figures;          ///< DIR/report_figures/*
  int tables = 0, sweeps = 0, studies = 0, cases = 0;  ///< what was found
  int curves = 0;                                      ///< powercurve.json files found
  int solutions = 0;  ///< solution.json files shown on their own (not points of a sweep)
  int farms = 0;      ///< farm.json files found
};

/// Writes DIR/report.html and DIR/report_figures/ (all-or-nothing). Interactive: every
/// solution's 3-D orbit with a time slider, its time series with the limits, its constraint
/// activity and switched-off limits (its "envelope" and "warnings"), its convergence per
/// homotopy stage and its settings; Table I with a verdict per number; the Pareto fronts, power
/// curves, study main effects and farms. Print figures and tables: Table I as computed beside
/// the paper, paper Figs. 2–3 (ellipse-frame trajectories of the b = 5.5 m and b = 26 m cases
/// found), Fig. 4 (every sweep's front with the table's cases marked), the Fig. 1 farm with the
/// unit size d = 2R of case B (or the first converged case), each sweep's points, and each
/// study's points (best first for a paper-case study) with the figures `awefarm study` drew.
/// @throws InputError("DIR", dir, rule) if DIR is not a folder or holds none of those results;
///   InputError naming the file for a result it cannot read.
/// `farm_case` (A–E, 0: B or the first converged case) chooses the unit of the farm figure.
/// @throws InputError("--farm-case", …) if that case is not among the converged cases found.
ReportResult write_report(const std::filesystem::path& dir, char farm_case = 0);

/// `svg` with `prefix` put before every internal id and every reference to one (id="X",
/// href="#X" and xlink:href="#X", url(#X)), so that several SVGs can be inlined into one HTML
/// page without their ids clashing.
std::string prefix_svg_ids(const std::string& svg, const std::string& prefix);

}  // namespace awefarm::plot
