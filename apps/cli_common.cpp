#include "apps/cli_common.h"
#include "apps/flow_options.h"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "msp/core/errors.h"
#include "msp/io/atomic_file.h"

namespace msp::cli {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool parse_double(const std::string& s, double& x) {
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, x);
  return ec == std::errc() && ptr == end && !s.empty();
}

std::string join(const std::vector<std::string>& words, const std::string& sep) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : sep) + w;
  return out;
}

}  // namespace

void add_common_options(CLI::App* sub, CommonOptions& o) {
  sub->add_flag("-q,--quiet", o.quiet, "No progress, warnings or details on stderr (errors are still printed)");
  sub->add_flag("-v,--verbose", o.verbose, "Progress phases with their durations and per-iteration lines on stderr, "
                                           "also when stderr is not a terminal");
  sub->add_option("--threads", o.threads, "Worker threads (0: all cores)")->check(integer_range(0, 4096));
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0;
        if (!parse_double(s, x)) return "'" + s + "' is not a number";
        return x > 0 ? "" : "'" + s + "' must be positive";
      },
      "> 0", "positive");
}

CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0;
        if (!parse_double(s, x)) return "'" + s + "' is not a number";
        return x >= 0 ? "" : "'" + s + "' must not be negative";
      },
      ">= 0", "non-negative");
}

CLI::Validator integer_range(long lo, long hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        long x = 0;
        const char* end = s.data() + s.size();
        const auto [ptr, ec] = std::from_chars(s.data(), end, x);
        if (ec != std::errc() || ptr != end || s.empty()) return "'" + s + "' is not an integer";
        return x >= lo && x <= hi ? "" : "'" + s + "' is outside " + range;
      },
      range, "integer range");
}

CLI::Validator output_file(const std::vector<std::string>& extensions, bool allow_stdout) {
  const std::string expected = join(extensions, ", ");
  return CLI::Validator(
      [extensions, allow_stdout, expected](std::string& s) -> std::string {
        if (s == "-")
          return allow_stdout ? "" : "'-' (standard output) is accepted by --json only; give a file name";
        namespace fs = std::filesystem;
        const fs::path path(s);
        std::error_code ec;
        if (fs::is_directory(path, ec)) return s + ": is a directory";
        const std::string ext = lower(path.extension().string());
        if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end())
          return s + ": unknown output format '" + ext + "' (expected " + expected + ")";
        const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
        if (!fs::exists(dir, ec)) return s + ": the folder " + dir.string() + " does not exist";
        if (!fs::is_directory(dir, ec)) return s + ": " + dir.string() + " is not a folder";
        if (::access(dir.c_str(), W_OK) != 0) return s + ": the folder " + dir.string() + " is not writable";
        return "";
      },
      "FILE(" + expected + ")", "output file");
}

void add_stdin_format(CLI::App* sub, std::string& format) {
  sub->add_option("--format", format, "Format of a mesh read from standard input ('-' as the mesh)")
      ->check(CLI::IsMember({"obj", "off", "ply", "stl"}, CLI::ignore_case));
}

std::vector<std::string> option_names(const CLI::App& sub) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  for (const CLI::App* s : sub.get_subcommands({})) names.push_back(s->get_name());
  return names;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

CLI::Validator scheme_names(bool with_inversive) {
  const std::string list = with_inversive ? "vertex-scaling|circle-packing|inversive-distance"
                                          : "vertex-scaling|circle-packing";
  return CLI::Validator(
      [with_inversive, list](std::string& s) -> std::string {
        const std::string canonical = canonical_scheme(s, with_inversive);
        if (canonical.empty())
          return "'" + s + "' is not a scheme (" + list + "; old names yamabe, thurston" +
                 (with_inversive ? ", inversive" : "") + ")";
        s = canonical;
        return "";
      },
      list, "scheme");
}

// ---- RunContext ----

RunContext::RunContext(std::string command, const CommonOptions& options, const std::string& json_path)
    : command_(std::move(command)),
      json_path_(json_path),
      quiet_(options.quiet),
      verbose_(options.verbose && !options.quiet),
      progress_(Progress::for_stderr(options.quiet, options.verbose)) {
  threads_ = options.threads > 0 ? options.threads : std::max(1, tbb::info::default_concurrency());
  thread_limit_ = std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                        static_cast<std::size_t>(threads_));
  if (json_path_ == "-") {  // the report alone on stdout: the summary goes to stderr
    std::fflush(stdout);
    saved_stdout_ = ::dup(STDOUT_FILENO);
    if (saved_stdout_ < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
      throw IOError("standard output: cannot redirect it to stderr");
  }
  detail("threads: " + std::to_string(threads_) + " (TBB limit " +
         std::to_string(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)) + ")");
}

RunContext::~RunContext() {
  if (saved_stdout_ >= 0) {
    std::fflush(stdout);
    ::dup2(saved_stdout_, STDOUT_FILENO);
    ::close(saved_stdout_);
  }
}

void RunContext::warn(const std::string& text) const {
  if (!quiet_) std::cerr << "msp " << command_ << ": warning: " << text << "\n";
}

void RunContext::detail(const std::string& text) {
  if (verbose_) std::cerr << "msp " << command_ << ": " << text << "\n";
}

void RunContext::warn_ignored(const CLI::App& sub, const std::string& option, const std::string& why) const {
  if (sub.count(option) > 0) warn(option + " is ignored: " + why);
}

void stamp_report(nlohmann::json& j, int threads) {
  j["schema_version"] = report_schema_version;
  j["threads"] = threads;
}

void RunContext::write_report(nlohmann::json j) const {
  if (json_path_.empty()) return;
  stamp_report(j, threads_);
  const std::string text = j.dump(2) + "\n";
  if (json_path_ != "-") {
    write_file_atomically(json_path_, text);
    return;
  }
  std::fflush(stdout);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(saved_stdout_, text.data() + done, text.size() - done);
    if (n <= 0) throw IOError("standard output: cannot write the report");
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace msp::cli
