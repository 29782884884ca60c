#pragma once
// Shared by the msp benchmarks: medians, the peak RSS of the current process, the --corpus option
// and the check that a selected case's mesh exists, and a runner that runs every case in its own
// child process (fork), so that "peak RSS" (getrusage ru_maxrss of the child) is the peak of that
// case alone.
#include <CLI/CLI.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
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

//! Adds --corpus DIR to app, defaulting to MSP_CORPUS_DIR at configure time (may be empty).
inline CLI::Option* add_corpus_option(CLI::App& app, std::string& corpus) {
  corpus = MSP_BENCH_CORPUS_DIR;
  return app.add_option("--corpus", corpus, "the shared mesh corpus (docs/testing.md)")->capture_default_str();
}

//! True if the case is not selected by filter (a substring of its name) or its mesh file exists;
//! otherwise says on stderr which file is missing and returns false (the benchmark then exits 2).
inline bool mesh_present(const std::string& case_name, const std::string& filter, const std::filesystem::path& file) {
  if (!filter.empty() && case_name.find(filter) == std::string::npos) return true;
  if (std::filesystem::is_regular_file(file)) return true;
  std::fprintf(stderr, "case \"%s\": mesh not found: '%s' (give its folder with --corpus or its path, or leave the case "
               "out with --case)\n", case_name.c_str(), file.string().c_str());
  return false;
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
