// Options that extract and verify share.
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

}  // namespace kpe::cli
