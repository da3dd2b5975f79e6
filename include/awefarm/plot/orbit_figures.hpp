#pragma once
// The figures of one solved orbit (awefarm solve's orbit.* and timeseries.*, docs/figures.md).
#include "awefarm/plot/figure.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::plot {

/// Side view x–z and front view y–z of every node's path (reel-out and reel-in in different
/// colours) with the tether at t = 0; with the flight cylinder, also the ellipse-frame view ŷ–ẑ
/// with the ellipse boundary of paper eqs. (11)–(15) (solution's R and θe, margin option).
/// The solution must have a grid (AWEFARM_DEMAND).
Figure orbit_figure(const study::OrbitSolution& solution, const study::OrbitProblem& problem);

/// Power, tether force(s), l_t and l̇_t over one period, the reel-out phase shaded. With the
/// collocation `degree` d (> 0), power and forces (algebraic: they jump where the piecewise-
/// constant controls switch) are drawn per interval, through its d points, never across an
/// interval boundary. The solution must have a grid (AWEFARM_DEMAND).
Figure timeseries_figure(const study::OrbitSolution& solution, int degree = 0);

}  // namespace awefarm::plot
