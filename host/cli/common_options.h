// Options that extract, verify and kpg eval share, and --memory alone.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace kpe::cli {

struct CommonOptions {
  std::string profile = "paper";
  std::optional<double> threshold;
  std::string device;
  int64_t memory_mb = 256;
  bool quiet = false;
};

// --profile, --threshold, --memory, --quiet (each command adds its own --device).
void add_common_options(CLI::App* sub, CommonOptions& o);
// --memory alone, for commands whose other options differ.
void add_memory_option(CLI::App* sub, int64_t& memory_mb);

// Option checks whose messages say what is accepted in plain words
// ("--memory: must be from 16 to 1048576, not 8"); CLI11's own print the
// limits of the type instead ("[0 - 1.79769e+308]").
CLI::Validator non_negative();  // a number >= 0
CLI::Validator positive();      // a finite number > 0 (not inf or nan)
CLI::Validator between(int64_t lo, int64_t hi);  // an integer in [lo, hi]
// Input files: an existing regular file (a FIFO or device would block the
// run forever), or also a folder for `file_or_folder`.
CLI::Validator input_file();
CLI::Validator input_file_or_folder();
// Output paths: not empty and not too long for the filesystem (see
// check_output_name): such a name would fail only after a whole run.
CLI::Validator output_path();

}  // namespace kpe::cli
