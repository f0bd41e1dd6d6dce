#pragma once
// Helpers for tests that run a fesarm command-line binary as a child process:
// a fresh temporary directory, a command's exit code, and "start it, wait
// until it is ready, send it a signal" for the kill-and-resume tests.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <csignal>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fesarm::test {

// A new, empty directory under the system's temporary directory.
inline std::string make_temp_dir(const std::string& prefix) {
  std::string t = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
  REQUIRE(::mkdtemp(t.data()) != nullptr);
  return t;
}

// Runs a shell command; its exit code, or -1 if it did not exit normally.
inline int exit_code(const std::string& shell_command) {
  const int st = std::system(shell_command.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Starts argv[0] with argv (stdout and stderr to /dev/null), polls `ready`
// every poll_us microseconds (at most max_polls times), sends `sig` and
// reaps the child; returns its wait status.
inline int run_until_then_signal(const std::vector<std::string>& argv, const std::function<bool()>& ready,
                                 int sig, int poll_us, int max_polls) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::fflush(nullptr);  // no duplicated buffered output in the child
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) ::_exit(126);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  for (int i = 0; i < max_polls && !ready(); ++i) ::usleep(static_cast<useconds_t>(poll_us));
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace fesarm::test
