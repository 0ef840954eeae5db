// kpe describe: the motions of a KP file, or of a motion corpus (extracted
// first, with indicators for salience), as phrase-run descriptions.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/describe/kp_timeline_svg.h"
#include "engine/describe/motion_description.h"
#include "engine/kp/catalog.h"
#include "engine/kpg/amplitude_criterion.h"

namespace kpe {

struct DescribeRequest {
  std::string input;  // KP file or motion corpus .h5
  std::string name;   // one sequence; empty: every sequence
  // Which runs are described (min_run: frames a sign must last). The
  // amplitude criteria need indicators: a KP file without them is described
  // under sign, and `note` told so once, after the last sequence.
  CriterionSettings criterion{Criterion::sign, 5, {}};
  std::function<void(const std::string&)> note;
  std::string device = "auto";  // corpus input only
  Profile profile = Profile::paper;
  std::optional<double> threshold;
  int threads = 0;
  // Bytes for the KP (and a corpus's motion) read at once: a sequence longer
  // than that is read, extracted and described in pieces.
  int64_t memory_budget = 256ll << 20;
  // Runs kept per sequence (PhraseRunCollector), and cells of its timeline
  // (KpTimelineBuilder): the CLI derives it from --memory (kDescribedRunBytes
  // each).
  int64_t max_runs = kAllRuns;
  // Also the KP timeline; then the input (or --name) must select one sequence.
  bool timeline = false;
};

// What a run kept by a description costs, about: the run, its clause with
// its text and its place in a sentence, with the slack of growing vectors
// (measured at 330 bytes a run: 305 MiB more for a million runs), or a cell
// of the SVG timeline with its markup.
inline constexpr int64_t kDescribedRunBytes = 384;

// A motion's description has its frames in the sequence's own rate (a
// corpus's /fps; a KP file's 30 fps), its timeline in KP frames (kp_fps).
struct DescribedMotion {
  std::string name;
  MotionDescription description;
  std::optional<KpTimeline> timeline;  // with DescribeRequest::timeline
  double kp_fps = 30.0;
};

struct DescribeResult {
  Profile profile = Profile::paper;  // of the KP described (a KP file's own)
  std::vector<uint8_t> available;
  std::vector<DescribedMotion> motions;
};

// Each motion described, handed over as it is finished: `header` holds the
// profile and availability (no motions), `motion` is the caller's.
using DescribedMotionSink = std::function<void(const DescribeResult& header, DescribedMotion&& motion)>;

// Memory: the batches of --memory plus one sequence's description (at most
// max_runs runs, and the timeline's cells) at a time.
// Errors: no sequence named `name` ("FILE: no sequence 'NAME'; did you mean
// 'PREFIX/NAME'? (...)", closest_names.h), a timeline
// asked of more than one sequence, a file that is neither a KP file nor a
// motion corpus, --min-run below 1; all before the first motion is handed over.
void describe_each(const DescribeRequest& request, const DescribedMotionSink& sink);

// describe_each, the motions collected.
DescribeResult run_describe(const DescribeRequest& request);

// DescribeJsonWriter's JSON of the motions of `result`.
std::string describe_json(const DescribeResult& result);

}  // namespace kpe
