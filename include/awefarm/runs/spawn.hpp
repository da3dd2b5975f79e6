#pragma once
/// @file spawn.hpp
/// Starting one run's process: the one way both backends of the run engine do it (the local
/// backend, src/runs/engine.cpp, and the MPI launcher's worker ranks, apps/awefarm_mpi). Header
/// only and free of every awefarm library: awefarm-mpi includes it and links none of them
/// (docs/runs.md "Backends").

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace awefarm::runs {

/// Forks and executes `args` (args[0] an absolute path) with stdout and stderr into the file
/// `log` (created or truncated). The child dies with its parent (PR_SET_PDEATHSIG = SIGKILL, so
/// no orphan keeps writing into a folder that a resumed engine cleans up), and starts with the
/// default action for SIGINT, SIGTERM, SIGHUP and SIGPIPE whatever its parent ignores or
/// handles. After fork() only async-signal-safe calls; a child that cannot open `log` or exec
/// exits with 127. Returns the child's pid, or -1 if fork() failed (errno set).
inline pid_t spawn_logged(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& x : a) argv.push_back(x.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::signal(s, SIG_DFL);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) ::_exit(127);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  ::close(fd);
  ::execv(argv[0], argv.data());
  ::_exit(127);
}

/// A pidfd of child `pid` (pollable: readable once it exits), or -1 where the kernel or the C
/// library has none (then the caller polls waitpid).
inline int open_pidfd(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
#else
  (void)pid;
  return -1;
#endif
}

}  // namespace awefarm::runs
