#pragma once
/// @file intervals.hpp
/// The one rule for a number of collocation intervals N (the OCP's grid, the coarse grid of the
/// mesh continuation, command-line overrides): 4 ≤ N ≤ 2000.

#include <string_view>

namespace awefarm::ocp {

inline constexpr int kMinIntervals = 4;     ///< fewer cannot carry a reel-out and a reel-in phase
inline constexpr int kMaxIntervals = 2000;  ///< far beyond the paper's 100; guards memory

/// @throws InputError("field = n: must be in [4, 2000]") unless kMinIntervals ≤ n ≤ kMaxIntervals.
void require_interval_count(int n, std::string_view field);

}  // namespace awefarm::ocp
