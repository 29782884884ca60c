#pragma once
//! What every subcommand shares (docs/cli.md "Conventions"): the usage-error type (exit 2, one
//! prefix), the checks that run while the command line is parsed (numbers, output paths and
//! their extensions, before any work), -q/-v/--threads, warnings for ignored options, and the
//! run context that applies --threads, keeps stdout clean for `--json -` and writes reports with
//! their schema_version. A new subcommand calls add_common_options, checks its outputs with
//! output_file and writes its report through RunContext::write_report.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "msp/core/progress.h"

namespace msp::cli {

//! The version of every JSON report's layout (the key "schema_version", an integer). It grows
//! when a key is removed or changes meaning; added keys do not change it.
inline constexpr int report_schema_version = 1;

//! The keys every report carries, whoever writes it (the CLI, the Python module): schema_version
//! and threads (the parallelism in force).
void stamp_report(nlohmann::json& j, int threads);

//! A bad command line found after parsing (an impossible combination, an output msp cannot
//! write): main prints "msp <command>: error: <what>" and exits exit_code::usage.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CommonOptions {
  bool quiet = false;    //!< no progress, no warnings, no --verbose detail
  bool verbose = false;  //!< progress phases and per-iteration lines on stderr even when it is not a terminal
  int threads = 0;       //!< 0: every core TBB sees
};

//! Adds -q,--quiet, -v,--verbose and --threads N.
void add_common_options(CLI::App* sub, CommonOptions& o);

//! Parse-time checks with short messages (CLI11's own print the whole double range).
CLI::Validator positive_number();
CLI::Validator non_negative_number();
CLI::Validator integer_range(long lo, long hi);

//! An output file option: the extension (case-insensitive) is one of `extensions` (".json"),
//! the folder exists, is a folder and is writable. allow_stdout: "-" means standard output.
CLI::Validator output_file(const std::vector<std::string>& extensions, bool allow_stdout = false);

//! Adds --format obj|off|ply|stl: the format of a mesh read from standard input ("-").
void add_stdin_format(CLI::App* sub, std::string& format);

//! The option names of `sub` (long and short, with dashes) and its subcommands' names.
std::vector<std::string> option_names(const CLI::App& sub);
//! The candidate nearest to `word` by Levenshtein distance, if it is near enough to be a
//! likely typo (distance at most max(2, |word| / 3)); empty otherwise.
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates);
//! Levenshtein edit distance (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b);

//! Canonical flow scheme names with the old names as aliases (docs/cli.md "Schemes"):
//! vertex-scaling (yamabe), circle-packing (thurston), inversive-distance (inversive).
CLI::Validator scheme_names(bool with_inversive);

//! One subcommand's run: applies --threads (tbb::global_control) for its lifetime; with
//! json_path "-" sends everything printed on stdout to stderr so that stdout holds the report
//! alone.
class RunContext {
 public:
  RunContext(std::string command, const CommonOptions& options, const std::string& json_path);
  ~RunContext();
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  Progress& progress() { return progress_; }
  int threads() const { return threads_; }
  bool verbose() const { return verbose_; }
  //! "msp <command>: warning: <text>" on stderr, unless --quiet.
  void warn(const std::string& text) const;
  //! A detail line on stderr with --verbose.
  void detail(const std::string& text);
  //! Warns that `option` was given but has no effect because `why`.
  void warn_ignored(const CLI::App& sub, const std::string& option, const std::string& why) const;
  //! Adds schema_version and threads (the --threads setting in force) and writes j (indented) to the --json path, or to stdout for "-";
  //! nothing when the path is empty.
  void write_report(nlohmann::json j) const;

 private:
  std::string command_, json_path_;
  bool quiet_ = false, verbose_ = false;
  int threads_ = 1;
  int saved_stdout_ = -1;
  Progress progress_;
  std::shared_ptr<void> thread_limit_;
};

}  // namespace msp::cli
