#pragma once
// Shared by the msp benchmarks: medians, the peak RSS of the current process, and a runner that
// runs every case in its own child process (fork), so that "peak RSS" (getrusage ru_maxrss of the
// child) is the peak of that case alone.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace msp::bench {

inline double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

inline double peak_rss_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

//! For every case whose name contains filter: run(case) in a child process, which prints its
//! table row and returns its exit code (an exception prints a "failed" row). Returns 0 if every
//! child exited with 0, 1 if one did not, 2 if fork failed.
template <class Case, class Run>
int run_cases_in_processes(const std::vector<Case>& cases, const std::string& filter, Run run) {
  int failures = 0;
  for (const Case& c : cases) {
    if (!filter.empty() && c.name.find(filter) == std::string::npos) continue;
    const pid_t pid = fork();
    if (pid < 0) {
      std::perror("fork");
      return 2;
    }
    if (pid == 0) {
      int rc = 3;
      try {
        rc = run(c);
      } catch (const std::exception& e) {
        std::printf("| %s | failed: %s |\n", c.name.c_str(), e.what());
      }
      std::fflush(stdout);
      std::fflush(stderr);
      _exit(rc);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) std::printf("| %s | failed: signal %d |\n", c.name.c_str(), WTERMSIG(status));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace msp::bench
