// A KP sequence in words: every phrase run that counts under the criterion
// (amplitude_criterion.h: at least `min_run` frames, and under the amplitude
// criteria a size), a run directly followed by a run of the opposite sign
// merged into one sign change ("left wrist moves upwards then downwards"),
// grouped into time spans and ordered within a span by salience.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/phrase_runs.h"

namespace kpe {

struct PhraseRun {
  int column = 0;
  int sign = 1;
  FrameRange frames;
  double magnitude = 0.0;  // mean |indicator| over the run; 0 without indicators
  double amplitude = 0.0;  // run_amplitude.h; 0 without indicators
  // The amplitude over its type's minimum under the amplitude criterion
  // (adaptive: the raised minimum), so that types of different units
  // compare: 2 is twice what would count. 0 without indicators.
  double salience = 0.0;
  bool operator==(const PhraseRun&) const = default;
};

// One clause of a sentence: a run, or two runs forming a sign change.
struct DescribedPhrase {
  std::string text;
  FrameRange frames;
  double magnitude = 0.0;
  double salience = 0.0;  // the larger of its runs'
  // A dynamic phrase (PP, PDP, LAP, GVP) or a sign change; otherwise a
  // relation (PRPP, LOP) that merely holds.
  bool motion = false;
};

// "0.0-1.2 s: A; B; C": phrases that start within one second of the span's
// first start, most salient first: motion before relations that merely hold
// (which would otherwise bury it: most relations hold all along), then
// (but under sign) larger salience, then longer, then larger magnitude;
// ties keep start order.
struct DescriptionSpan {
  FrameRange frames;  // from the first start to the last end of its phrases
  std::vector<DescribedPhrase> phrases;
};

struct MotionDescription {
  int64_t frames = 0;
  double fps = 30.0;
  Criterion criterion = Criterion::sign;
  // The standing height the minimums were scaled by, and the minimum
  // amplitude (margin) of each type the runs were held to: under adaptive,
  // the dynamic types' raised ones; all 0 under sign.
  double height = kReferenceHeight;
  PerType min_amplitude{};
  bool with_amplitudes = false;  // the runs' amplitudes are known (indicators came)
  std::vector<PhraseRun> runs;  // every run, by start frame then column
  std::vector<DescriptionSpan> spans;
  // The frames the runs describe: all `frames`, or the first ones only when
  // the sequence has more runs than the collector keeps (max_runs).
  int64_t described_frames = 0;
  int64_t max_runs = 0;
  bool cut() const { return described_frames < frames; }
};

// No limit on the runs a collector keeps.
inline constexpr int64_t kAllRuns = INT64_MAX;

// describe_motion of a sequence that comes in pieces, in order (a long one
// is read and extracted in batches). It holds the run open in each available
// column with the sum of its |indicator|, and the runs found so far: as many
// as the description lists, which is the output's size, not the input's
// (at most frames / min_run per column and sign). A sequence that flickers
// has millions of runs in a few megabytes of file, so the runs kept are
// bounded: once `max_runs` runs have ended, the runs open then end there and
// the rest of the sequence is not described (MotionDescription::cut()).
//
// Under the amplitude criteria the indicators are needed (a null `indicators`
// counts as all 0); the runs a criterion drops are not kept (adaptive keeps
// those above its floor until the sequence's intensity is known).
class PhraseRunCollector {
 public:
  // `available`: kNumPhrases entries or empty (all). `height`: the body's
  // standing height (amplitude_criterion.h); `threshold`: the extraction's.
  PhraseRunCollector(const Catalog& catalog, std::span<const uint8_t> available, const CriterionSettings& criterion,
                     double height, double threshold, int64_t max_runs = kAllRuns);
  // Under sign.
  PhraseRunCollector(const Catalog& catalog, std::span<const uint8_t> available, int min_run,
                     int64_t max_runs = kAllRuns);
  // The frames of the sequence from `first_frame` on; `indicators`:
  // [piece.frames, kNumPhrases] or null.
  void add(const KpSequence& piece, const float* indicators, int64_t first_frame);
  // After the last piece, of a sequence of `frames` frames.
  MotionDescription finish(int64_t frames, double fps);

 private:
  struct Column {
    int column;
    PhraseType type;
    AmplitudeRunTracker runs;
    double magnitude_sum = 0.0;  // of the open run
    bool open = false;           // a run was open after the last frame fed
  };
  void ended(const Column& c, const std::optional<AmplitudeRun>& run);
  // Ends every open run at `frames`.
  void end_open_runs(int64_t frames);

  const Catalog* catalog_;
  CriterionSettings criterion_;
  double height_;
  PerType minimum_;    // min_amplitudes of criterion_
  PerType reference_minimum_;  // the default minimums for this body (salience where no minimum applies)
  PerType intensity_{};  // the largest amplitude of a run of each type so far
  int64_t max_runs_;
  std::optional<int64_t> stopped_at_;  // the frame the run limit stopped the description at
  std::vector<Column> columns_;
  std::vector<PhraseRun> runs_;
  bool with_indicators_ = false;
};

// `available`: kNumPhrases entries or empty (all); `indicators`: [frames,
// kNumPhrases] or null.
MotionDescription describe_motion(const KpSequence& seq, const Catalog& catalog, std::span<const uint8_t> available,
                                  const float* indicators, int min_run, double fps = 30.0);
// Under `criterion`, for a body of `height` and an extraction `threshold`.
MotionDescription describe_motion(const KpSequence& seq, const Catalog& catalog, std::span<const uint8_t> available,
                                  const float* indicators, const CriterionSettings& criterion, double height,
                                  double threshold, double fps = 30.0);

// `d` (frames at `kp_fps`) with its frames in a source rate: a frame range
// [a, b] covers the time a / kp_fps .. (b + 1) / kp_fps, so it becomes the
// source frames floor(a r / kp_fps) .. ceil((b + 1) r / kp_fps) - 1 (at
// least the first), of `source_frames` in all.
void to_source_rate(MotionDescription& d, double kp_fps, double source_fps, int64_t source_frames);

// One line per span: "0.00-1.20 s (frames 0-35): the person moves forwards;
// ...", at most `max_phrases` phrases each (0: all), then "(and K more)";
// for a cut description a last line that says where and why it stops.
std::string description_text(const MotionDescription& description, int max_phrases = 0);

}  // namespace kpe
