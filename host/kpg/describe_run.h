// kpe describe: the motions of a KP file, or of a motion corpus (extracted
// first, with indicators for salience), as phrase-run descriptions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/describe/motion_description.h"
#include "engine/kp/catalog.h"

namespace kpe {

struct DescribeRequest {
  std::string input;  // KP file or motion corpus .h5
  std::string name;   // one sequence; empty: every sequence
  int min_run = 5;
  std::string device = "auto";  // corpus input only
  Profile profile = Profile::paper;
  std::optional<double> threshold;
  int threads = 0;
};

struct DescribedMotion {
  std::string name;
  std::vector<int8_t> kp;  // [frames, kNumPhrases]
  MotionDescription description;
  KpSequence sequence() const { return {kp.data(), static_cast<int64_t>(kp.size() / kNumPhrases)}; }
};

struct DescribeResult {
  Profile profile = Profile::paper;  // of the KP described (a KP file's own)
  std::vector<uint8_t> available;
  std::vector<DescribedMotion> motions;
};

// Errors: no sequence named `name` ("FILE: no sequence 'NAME'"), a file that
// is neither a KP file nor a motion corpus, --min-run below 1.
DescribeResult run_describe(const DescribeRequest& request);

// {"name", "frames", "fps", "runs": [{"phrase", "column", "sign", "text",
// "frames": [first, last], "seconds": [start, end], "magnitude"}],
// "sentences": [{"frames", "seconds", "text"}]} per motion, as a JSON array.
std::string describe_json(const DescribeResult& result);

}  // namespace kpe
