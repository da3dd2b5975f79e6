#pragma once
/// @file engine.hpp
/// The run engine behind `awefarm table`, `pareto` and `study` (docs/runs.md): a set of
/// independent solves, each `awefarm solve SCENARIO --out DIR --set KEY=VALUE ...` in a child
/// process of the awefarm binary, with an optional warm start from another run's
/// nlp_point.json (a dependency: the run starts only after that run finished).
///
/// Folder layout (the same for every command and backend): every run is a complete folder
/// ROOT/<id>/ (solution.json, nlp_point.json on success, figures, solve.log, run.json). It is
/// solved in a staging folder <parent>/.tmp_<name>/ and renamed into place when the child has
/// exited, whatever the outcome, so a folder under its final name is always a finished run and
/// a failed run keeps its log. run.json (written last) holds the run's identity (scenario text,
/// overrides, options) and its outcome; --resume reuses a finished run only if its identity is
/// unchanged and refuses the folder otherwise.
///
/// Outcomes: converged; failed (IPOPT status and stage, from solution.json); error (the child
/// exited with another code, e.g. 2 for an input error); crashed (a signal such as SIGSEGV);
/// killed (SIGKILL/SIGTERM/SIGINT/SIGHUP from outside the engine); skipped (its warm start did
/// not converge); interrupted (the engine itself was stopped by SIGINT/SIGTERM: the signal is
/// forwarded to every child, their staging folders are removed, nothing else changes, and
/// --resume continues). Resuming reuses converged, failed, error and skipped runs and solves
/// crashed, killed and missing ones again.

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace awefarm::runs {

/// One run.
struct RunSpec {
  /// Unique name; the run's folder relative to the engine's root (may contain '/').
  std::string id;
  /// The base scenario: a file passed to the child as is (relative data paths resolve against
  /// its folder), or, when empty, `scenario_text` written to <run>/scenario.toml.
  std::filesystem::path scenario_file;
  std::string scenario_text;
  /// KEY=VALUE scenario overrides (docs/study.md "Overrides"), passed as --set.
  std::vector<std::string> overrides;
  /// Further `awefarm solve` options (e.g. {"--fixed-radius", "30"}); part of the identity.
  std::vector<std::string> args;
  /// Id of the run whose nlp_point.json starts this one (`solve --start`); "" for a cold start.
  /// Not part of the identity (it changes the path to the optimum, not the problem).
  std::string warm_start;
  /// A start point file (nlp_point.json schema) made by the caller, passed as `solve --start`
  /// when `warm_start` is empty (the power curve's predicted start, docs/powercurve.md). Not
  /// part of the identity either; the caller writes it before it adds the run.
  std::filesystem::path start_file;
  /// When the warm start did not converge: false (default) skips this run (outcome skipped),
  /// true solves it from its cold start instead.
  bool cold_if_warm_start_failed = false;
  /// Expected cost: among runs ready to start, the costliest starts first (ties: added first).
  double cost = 0;
  /// Caller's data, copied into run.json (e.g. the factor values of a study point).
  nlohmann::json tag;
};

enum class RunOutcome { kConverged, kFailed, kError, kCrashed, kKilled, kSkipped, kInterrupted };
const char* to_string(RunOutcome o);

/// The result of one run.
struct RunRecord {
  RunSpec spec;
  RunOutcome outcome = RunOutcome::kInterrupted;
  /// converged: ""; failed: "<IPOPT status> in stage '<stage>'"; error: "exit code N: <last
  /// log line>"; crashed/killed: "signal SIGSEGV"; skipped: why.
  std::string detail;
  int exit_code = -1;           ///< the child's exit code (-1: none)
  int signal = 0;               ///< the signal that ended the child (0: none)
  double wall_time = 0;         ///< [s] of the child (a resumed run: of its original solve)
  bool resumed = false;         ///< taken from a previous engine's finished folder
  std::string warm_start_used;  ///< the run id actually started from ("" cold)
  std::filesystem::path dir;    ///< ROOT/<id> (exists for every outcome but skipped/interrupted)
  nlohmann::json solution;      ///< the run's solution.json (discarded if none)
  bool finished() const { return outcome != RunOutcome::kInterrupted; }
};

/// "SIGSEGV" for SIGSEGV, etc.
std::string signal_name(int sig);

/// Where runs execute (docs/runs.md "Backends"). The engine keeps the folders, outcomes and the
/// scheduling; a launcher only starts commands and reports how they ended. The local backend
/// (the default) forks children; another backend (e.g. MPI ranks) only has to implement this.
class RunLauncher {
 public:
  virtual ~RunLauncher() = default;
  /// Runs at once.
  virtual int slots() const = 0;
  /// Starts `argv` (argv[0] the executable) with stdout and stderr into `log`; returns a handle.
  virtual long start(const std::vector<std::string>& argv, const std::filesystem::path& log) = 0;
  /// Waits up to `timeout_ms` for started commands to end; returns (handle, waitpid status) of
  /// those that ended (at once if some already have; early, maybe empty, on a signal).
  virtual std::vector<std::pair<long, int>> wait(int timeout_ms) = 0;
  /// Sends `sig` to a started command.
  virtual void signal(long handle, int sig) = 0;
  /// Non-zero (a signal number) once the backend itself has gone (the MPI job torn down by
  /// mpirun): the engine then stops as if it had received that signal, and the launcher's
  /// wait() reports every command still out as ended by SIGKILL.
  virtual int stopped() const { return 0; }
};

struct EngineOptions {
  int jobs = 0;         ///< runs at once (0: the number of cores)
  bool resume = false;  ///< reuse finished runs with an unchanged identity
  /// Without --resume: a run folder that already exists is replaced by the new run once it has
  /// finished (true), or refused up front with an InputError naming --resume (false).
  bool replace_existing = false;
  bool quiet = false;          ///< no progress on stderr
  std::string label = "runs";  ///< progress prefix, "[label id] ..."
  std::string executable;      ///< the awefarm binary (default: this program)
  /// Forward the children's stage changes (and every ~10 s their IPOPT iteration) to stderr.
  bool forward_progress = true;
  /// Where the runs execute (default: child processes here, `jobs` at once; otherwise the
  /// launcher's slots() at once).
  std::shared_ptr<RunLauncher> launcher;
  /// One-line description of a finished run for its progress line (default: its outcome).
  std::function<std::string(const RunRecord&)> describe;
};

/// The local backend: child processes on this machine. Construct, add() the runs (also from
/// the on_finished callback of run(), e.g. the next Pareto radius), run().
class RunEngine {
 public:
  /// Creates `root` and takes an exclusive lock on it (a second engine on the same folder is
  /// refused with an InputError).
  RunEngine(std::filesystem::path root, EngineOptions options);
  ~RunEngine();
  RunEngine(const RunEngine&) = delete;
  RunEngine& operator=(const RunEngine&) = delete;

  /// Adds a run. Checks its folder now: a finished folder with the same identity is reused
  /// (with --resume), one with another identity is an InputError, a leftover staging folder
  /// is removed. @throws InputError for a duplicate id, a changed or refused folder.
  void add(RunSpec spec);
  /// Slots not taken by running or ready runs (to decide how many runs to add next).
  int free_slots() const;
  int jobs() const;

  /// Runs until every added run has finished or the engine is interrupted (SIGINT/SIGTERM).
  /// `on_finished` is called once per run, in completion order (resumed runs first); it may
  /// add() more runs. Returns every record in the order the runs were added.
  std::vector<RunRecord> run(const std::function<void(const RunRecord&)>& on_finished = {});
  /// The signal that interrupted run() (0: none). A driver then writes no summary files and
  /// exits with 128 + signal; --resume continues.
  int interrupted() const;
  const RunRecord* find(const std::string& id) const;
  const std::filesystem::path& root() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The settings file a driver writes into its folder before its first run (pareto's sweep.json,
/// study's study_plan.json): --resume continues the folder only with the same settings.
struct DriverManifest {
  std::string file;                   ///< "sweep.json"
  std::string noun;                   ///< "sweep" (messages: "already holds a sweep")
  nlohmann::json doc;                 ///< the file's content
  std::vector<std::string> compared;  ///< keys of `doc` that must be unchanged to resume
  std::string settings;  ///< "another scenario, --intervals ..." (what a change is called)
};
/// Before the engine: a folder that holds `m.file` is refused without --resume, and with it
/// when a compared key differs; an --out that is a file is refused. @throws InputError.
void check_manifest(const std::filesystem::path& out, const DriverManifest& m, bool resume);
/// After the engine took the folder: writes `m.file` (atomically) unless it is there.
void write_manifest(const std::filesystem::path& out, const DriverManifest& m);

/// The exit code of a driver whose engine was interrupted by `sig` (128 + sig).
inline int interrupted_exit_code(int sig) { return 128 + sig; }

}  // namespace awefarm::runs
