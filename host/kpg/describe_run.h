// kpe describe: the motions of a KP file, or of a motion corpus (extracted
// first, with indicators for salience), as phrase-run descriptions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/describe/kp_timeline_svg.h"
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
  // Bytes for the KP (and a corpus's motion) read at once: a sequence longer
  // than that is read, extracted and described in pieces.
  int64_t memory_budget = 256ll << 20;
  bool timeline = false;  // also the KP timeline, when one sequence is described
};

struct DescribedMotion {
  std::string name;
  MotionDescription description;
  std::optional<KpTimeline> timeline;  // with DescribeRequest::timeline
};

struct DescribeResult {
  Profile profile = Profile::paper;  // of the KP described (a KP file's own)
  std::vector<uint8_t> available;
  std::vector<DescribedMotion> motions;
};

// Memory: the batches of --memory plus what is described (the runs, and
// the timeline's cells), which grows with the output, not the input.
// Errors: no sequence named `name` ("FILE: no sequence 'NAME'"), a file that
// is neither a KP file nor a motion corpus, --min-run below 1.
DescribeResult run_describe(const DescribeRequest& request);

// {"name", "frames", "fps", "runs": [{"phrase", "column", "sign", "text",
// "frames": [first, last], "seconds": [start, end], "magnitude"}],
// "sentences": [{"frames", "seconds", "text"}]} per motion, as a JSON array.
std::string describe_json(const DescribeResult& result);

}  // namespace kpe
