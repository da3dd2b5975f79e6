#pragma once
/// @file thread_launcher.hpp
/// The run engine's thread backend (docs/runs.md "Backends"): every run on a thread of this
/// process instead of a child process, for a caller that cannot fork the awefarm binary (the
/// Python package). The launcher only schedules: what a run does is the job it is given (the
/// drivers' in-process `awefarm solve`, drivers::solve_command), so the engine keeps the same
/// folders, logs and outcomes as with child processes.

#include <atomic>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "awefarm/runs/engine.hpp"

namespace awefarm::runs {

/// What a thread runs: the command line the engine built (`awefarm solve SCENARIO --out DIR
/// ...`, argv[0] the executable), printing what the child would print on stdout to `out` and on
/// stderr to `err`; `stop` is the signal the engine sent (0: none), for the job to poll. Returns
/// the exit code the command would have had. Both streams append to the run's log, `out` fully
/// buffered and `err` unbuffered, as a child's stdout and stderr redirected to one file are, so
/// the log holds the same lines in the same order.
using ThreadJob = std::function<int(const std::vector<std::string>& argv, std::FILE* out,
                                    std::FILE* err, const std::atomic<int>& stop)>;

/// A launcher that runs `jobs` (>= 1) jobs at once, each on its own thread. A job sent a signal
/// is reported as ended by that signal (as a child killed by it), whatever it returned; an
/// exception out of a job is exit code 1 with its message as the log's last line.
std::shared_ptr<RunLauncher> thread_launcher(int jobs, ThreadJob job);

}  // namespace awefarm::runs
