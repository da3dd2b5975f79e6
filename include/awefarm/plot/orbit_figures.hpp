#pragma once
// The figures of one solved orbit (awefarm solve's orbit.* and timeseries.*, docs/figures.md).
#include "awefarm/plot/figure.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::plot {

/// Every kite in its own colour, reel-out solid and reel-in dashed, the tethers at t = 0: an
/// oblique 3-D view, the side view x–z zoomed to the orbit with the whole tether as an inset and
/// the front view y–z; with the flight cylinder (2 × 2 views) also the ellipse-frame view ŷ–ẑ
/// with the ellipse boundary of paper eqs. (11)–(15) (solution's R and θe, margin option).
/// The solution must have a grid (AWEFARM_DEMAND).
Figure orbit_figure(const study::OrbitSolution& solution, const study::OrbitProblem& problem);

/// Power, tether force(s), l_t and l̇_t over one period, the reel-out phase shaded, the four
/// data boxes sharing one time axis. With the collocation `degree` d (> 0), power and forces
/// (algebraic: they jump where the piecewise-constant controls switch) are drawn through the
/// collocation points, broken only at an interval start where the interval's polynomial,
/// extrapolated to it, misses the previous end value by more than 1 % of the axis range.
/// The solution must have a grid (AWEFARM_DEMAND).
Figure timeseries_figure(const study::OrbitSolution& solution, int degree = 0);

}  // namespace awefarm::plot
