// Whether a KPG prompt holds in a motion's KP, and where. With m = min_run
// and a run as in phrase_runs.h, a prompt holds when:
//   single:        a run of the clause exists
//   repeat:        at least `repetitions` runs exist
//   flip:          for some i, frames i..i+m-1 have the first sign and
//                  i+m..i+2m-1 the opposite sign (every type)
//   sequence:      a run of B starts after the last frame of a run of A
//   simultaneous:  at least m consecutive frames on which both clauses hold
#pragma once

#include <optional>

#include "engine/kpg/phrase_runs.h"
#include "engine/kpg/prompt.h"

namespace kpe {

// A prompt matched against a sequence that comes in pieces, in order (a
// long sequence is extracted in batches). It holds the runs open at the end
// of a piece and what the prompt has seen so far (the count of runs, A's
// first run, the run before), never the frames: its memory is fixed.
class PromptMatcher {
 public:
  PromptMatcher(const Prompt& prompt, int min_run);
  // The frames of the sequence from `first_frame` on (the frame after the
  // last piece's).
  void add(const KpSequence& piece, int64_t first_frame);
  // After the last piece, of a sequence of `frames` frames: as
  // evaluate_prompt.
  std::optional<FrameRange> finish(int64_t frames);

 private:
  void clause_run(int clause, const ValueRun& run);
  void joint_run(const ValueRun& run);

  Prompt prompt_;
  int min_run_;
  RunTracker first_, second_, both_;  // the clauses' columns; both clauses at once
  int runs_ = 0;                      // single and repeat: runs of the clause so far
  int64_t first_start_ = 0;           // their first's first frame
  std::optional<ValueRun> previous_;  // flip: the run before, in the clause's column
  std::optional<FrameRange> a_;       // sequence: A's first run
  std::optional<FrameRange> found_;
};

// The frames where the prompt holds (the earliest occurrence: the run, the
// first `repetitions` runs, the 2m flip frames, A's run to B's run, the joint
// stretch), or nullopt when it does not.
std::optional<FrameRange> evaluate_prompt(const Prompt& prompt, const KpSequence& seq, int min_run);

}  // namespace kpe
