// `kpe verify`: runs the CPU reference and a Vulkan device over a corpus and
// reports, per phrase type, how many cells differ and the largest indicator
// difference.
#pragma once

#include <optional>
#include <string>

#include "engine/kp/kp_compare.h"

namespace kpe {

struct VerifyRequest {
  std::string corpus;
  std::string device = "vulkan";
  Profile profile = Profile::paper;
  std::optional<double> threshold;
  int64_t memory_budget = int64_t{256} << 20;
  bool quiet = false;
};

struct VerifyReport {
  KpComparison comparison;
  int64_t frames = 0, sequences = 0;
  std::string device;
  double threshold = 0;
};

VerifyReport run_verify(const VerifyRequest& request);
std::string format_verify_report(const VerifyReport& report);

}  // namespace kpe
