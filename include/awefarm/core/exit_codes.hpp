#pragma once
/// @file exit_codes.hpp
/// The CLI's exit codes (README, docs/solve.md): 0 success, 1 an internal fault, 2 bad input
/// (nothing written), 3 a solver failure, 4 an output that could not be written (a full disk, no
/// permission: the OS error is printed; what was written is complete or absent, never truncated).

namespace awefarm {

inline constexpr int kExitInternal = 1, kExitInput = 2, kExitSolver = 3, kExitWriteError = 4;

}  // namespace awefarm
