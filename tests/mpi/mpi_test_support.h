#pragma once
// Helpers of the MPI tests (tests/mpi): mpirun's command line, starting a
// job in its own process group, waiting with a timeout, finding a rank's pid.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "optimisation/process_group.h"

namespace fesarm::test {

inline bool have_mpi() {
  if (fesarm::built_with_mpi() && std::string(FESARM_MPIEXEC).size()) return true;
  WARN("fesarm was built without MPI (FESARM_WITH_MPI=OFF): MPI test skipped");
  return false;
}

inline std::string mpirun(int ranks) {
  // --mca btl_vader_single_copy_mechanism none: containers often forbid
  // the cross-process memory access of the default.
  return std::string(FESARM_MPIEXEC) + " --oversubscribe --allow-run-as-root --mca btl_vader_single_copy_mechanism none -np " +
         std::to_string(ranks) + " ";
}

// Starts `shell_command` in its own process group; its pid (= group id).
inline pid_t start(const std::string& shell_command) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", ("exec " + shell_command).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

inline bool wait_for_file(const std::string& path, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(path)) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) return false;
    ::usleep(20000);
  }
  return true;
}

// The wait status of `pid` if it exits within timeout_s, else -1 (and it is killed).
inline int wait_with_timeout(pid_t pid, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    ::usleep(20000);
  }
  return status;
}

// The pid of MPI rank `rank` among the children of `parent` (mpirun), 0 if none.
inline pid_t rank_pid(pid_t parent, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string pid, comm, state;
    long ppid = 0;
    if (!(stat >> pid >> comm >> state >> ppid) || ppid != parent) continue;
    std::ifstream env(e.path() / "environ", std::ios::binary);
    std::string var;
    while (std::getline(env, var, '\0'))
      if (var == want) return static_cast<pid_t>(std::stol(name));
  }
  return 0;
}

// kill -9 of mpirun and every one of its `ranks` rank processes at once (a
// node lost). Open MPI starts each rank in a process group of its own, so
// killing mpirun's group alone leaves the ranks running until they notice;
// returns after they are gone (or after timeout_s).
inline void kill_job_and_ranks(pid_t job, int ranks, double timeout_s = 30.0) {
  std::vector<pid_t> workers;
  for (int r = 0; r < ranks; ++r)
    if (const pid_t w = rank_pid(job, r)) workers.push_back(w);
  ::kill(-job, SIGKILL);
  for (const pid_t w : workers) ::kill(w, SIGKILL);
  int status = 0;
  ::waitpid(job, &status, 0);
  const auto t0 = std::chrono::steady_clock::now();
  for (const pid_t w : workers)
    while (::kill(w, 0) == 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s)
      ::usleep(20000);
}

// Kills (SIGKILL) rank `rank` of the running mpirun job `job`, then checks
// that the job stops by itself within timeout_s (no hang), unsuccessfully,
// with mpirun's message naming the rank in the log at `log_path`.
inline void kill_rank_and_check_job_stops(pid_t job, int rank, const std::string& log_path, double timeout_s = 60.0) {
  pid_t worker = 0;
  for (int i = 0; i < 100 && !(worker = rank_pid(job, rank)); ++i) ::usleep(20000);
  REQUIRE(worker > 0);
  ::kill(worker, SIGKILL);
  const int status = wait_with_timeout(job, timeout_s);
  REQUIRE(status != -1);  // no hang
  CHECK_FALSE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  std::ifstream in(log_path);
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  INFO(log);
  CHECK_THAT(log, Catch::Contains("rank " + std::to_string(rank)) && Catch::Contains("signal 9"));
  ::usleep(200000);  // the other ranks' exit
}

}  // namespace fesarm::test
