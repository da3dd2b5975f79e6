#include "awefarm/runs/thread_launcher.hpp"

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "awefarm/core/error.hpp"

namespace awefarm::runs {
namespace {

class ThreadLauncher final : public RunLauncher {
 public:
  ThreadLauncher(int jobs, ThreadJob job) : slots_(jobs), job_(std::move(job)) {
    require(jobs >= 1, "jobs", jobs, "must be >= 1");
  }
  ~ThreadLauncher() override {
    std::unique_lock lock(mutex_);
    for (auto& [h, run] : runs_) run->stop.store(SIGKILL);
    for (auto& [h, run] : runs_) {
      std::thread t = std::move(run->thread);
      lock.unlock();
      if (t.joinable()) t.join();
      lock.lock();
    }
  }
  ThreadLauncher(const ThreadLauncher&) = delete;
  ThreadLauncher& operator=(const ThreadLauncher&) = delete;

  int slots() const override { return slots_; }

  long start(const std::vector<std::string>& argv, const std::filesystem::path& log) override {
    auto run = std::make_unique<Run>();
    Run* r = run.get();
    std::lock_guard lock(mutex_);
    const long handle = next_++;
    runs_.emplace(handle, std::move(run));
    r->thread = std::thread([this, r, argv, log] { execute(*r, argv, log); });
    return handle;
  }

  std::vector<std::pair<long, int>> wait(int timeout_ms) override {
    std::unique_lock lock(mutex_);
    auto any_done = [this] {
      for (const auto& [h, run] : runs_)
        if (run->done) return true;
      return false;
    };
    cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), any_done);
    std::vector<std::pair<long, int>> ended;
    for (auto it = runs_.begin(); it != runs_.end();) {
      if (!it->second->done) {
        ++it;
        continue;
      }
      it->second->thread.join();  // the job has returned; only its thread's exit is left
      ended.emplace_back(it->first, it->second->status);
      it = runs_.erase(it);
    }
    return ended;
  }

  void signal(long handle, int sig) override {
    std::lock_guard lock(mutex_);
    const auto it = runs_.find(handle);
    if (it == runs_.end()) return;
    int none = 0;
    it->second->stop.compare_exchange_strong(none, sig);
  }

 private:
  struct Run {
    std::thread thread;
    std::atomic<int> stop{0};
    bool done = false;  ///< guarded by mutex_
    int status = 0;     ///< waitpid-style: exit code << 8, or the signal number
  };

  void execute(Run& r, const std::vector<std::string>& argv, const std::filesystem::path& log) {
    int code = 127;  // as a child whose exec failed
    std::FILE* truncate = std::fopen(log.c_str(), "w");
    std::FILE* out = truncate ? std::fopen(log.c_str(), "a") : nullptr;
    std::FILE* err = out ? std::fopen(log.c_str(), "a") : nullptr;
    if (err) {
      std::setvbuf(err, nullptr, _IONBF, 0);
      try {
        code = job_(argv, out, err, r.stop);
      } catch (const std::exception& e) {
        std::fflush(out);
        std::fprintf(err, "awefarm: internal error: %s\n", printable(e.what(), 600).c_str());
        code = 1;
      } catch (...) {
        std::fflush(out);
        std::fprintf(err, "awefarm: internal error: unknown exception\n");
        code = 1;
      }
    }
    for (std::FILE* f : {out, err, truncate})
      if (f) std::fclose(f);
    std::lock_guard lock(mutex_);
    const int sig = r.stop.load();
    r.status = sig != 0 ? (sig & 0x7f) : (code & 0xff) << 8;
    r.done = true;
    cv_.notify_all();
  }

  const int slots_;
  const ThreadJob job_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<long, std::unique_ptr<Run>> runs_;
  long next_ = 1;
};

}  // namespace

std::shared_ptr<RunLauncher> thread_launcher(int jobs, ThreadJob job) {
  return std::make_shared<ThreadLauncher>(jobs, std::move(job));
}

}  // namespace awefarm::runs
