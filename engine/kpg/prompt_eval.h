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

// The frames where the prompt holds (the earliest occurrence: the run, the
// first `repetitions` runs, the 2m flip frames, A's run to B's run, the joint
// stretch), or nullopt when it does not.
std::optional<FrameRange> evaluate_prompt(const Prompt& prompt, const KpSequence& seq, int min_run);

}  // namespace kpe
