#include "host/cli/common_options.h"

#include <cmath>
#include <filesystem>
#include <optional>
#include <system_error>

#include "engine/base/error.h"
#include "engine/io/regular_file.h"
#include "host/cli/commands.h"
#include "host/hdf5/atomic_output.h"

namespace kpe::cli {
namespace {

int g_exit_status = 0;

// The number in `text`, or nullopt when it is not one.
template <class T>
std::optional<T> number_in(const std::string& text) {
  T value{};
  if (!CLI::detail::lexical_cast(text, value)) return std::nullopt;
  return value;
}

std::string input_problem(const std::string& path, bool folder_allowed) {
  std::error_code ec;
  if (folder_allowed && std::filesystem::is_directory(path, ec)) return {};
  try {
    check_regular_file(path);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

CLI::Validator non_negative() {
  return {[](std::string& text) -> std::string {
            const std::optional<double> v = number_in<double>(text);
            return v && *v >= 0 ? "" : "must be a number >= 0, not " + text;
          },
          "NUMBER >= 0", "non_negative"};
}

CLI::Validator positive() {
  return {[](std::string& text) -> std::string {
            const std::optional<double> v = number_in<double>(text);
            return v && *v > 0 && std::isfinite(*v) ? "" : "must be a finite number > 0, not " + text;
          },
          "NUMBER > 0", "positive"};
}

CLI::Validator between(int64_t lo, int64_t hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  return {[lo, hi, range](std::string& text) -> std::string {
            const std::optional<int64_t> v = number_in<int64_t>(text);
            return v && *v >= lo && *v <= hi ? "" : "must be an integer from " + range + ", not " + text;
          },
          "INT " + range, "between"};
}

CLI::Validator input_file() {
  return {[](std::string& path) { return input_problem(path, false); }, "FILE", "input_file"};
}

CLI::Validator input_file_or_folder() {
  return {[](std::string& path) { return input_problem(path, true); }, "PATH", "input_file_or_folder"};
}

CLI::Validator output_path() {
  return {[](std::string& path) -> std::string {
            if (path.empty()) return "the output path is empty";
            // An OutputError, not a usage message: it leaves parsing as the
            // run's one error line (exit 1), as an existing output does.
            check_output_name(path);
            return "";
          },
          "", "output_path"};
}

int exit_status() { return g_exit_status; }
void set_exit_status(int status) { g_exit_status = status; }

void add_memory_option(CLI::App* sub, int64_t& memory_mb) {
  sub->add_option("--memory", memory_mb, "memory for batches in flight, MB (default 256)")
      ->check(between(16, int64_t{1} << 20));
}

void add_common_options(CLI::App* sub, CommonOptions& o) {
  sub->add_option("--profile", o.profile, "phrase definitions: paper (default) or official (the released code)")
      ->check(CLI::IsMember({"paper", "official"}));
  sub->add_option("--threshold", o.threshold,
                  "class 0 below this |indicator| (default: paper 1e-4, official 1e-3)")
      ->check(non_negative());
  add_memory_option(sub, o.memory_mb);
  sub->add_flag("-q,--quiet", o.quiet, "no progress bar");
}

}  // namespace kpe::cli
