// How large a phrase run is, from the float indicators (extract.h) of its
// frames: KP's sign says that something moved, the amplitude says how far.
//   pp, pdp, lap  the total change over the run, |sum of the per-frame
//                 changes| (metres; radians for lap): the change from the
//                 frame before the run to its last frame
//   gvp           the distance travelled along the axis, |sum of the
//                 per-frame velocities| (metres)
//   prpp, lop     the margin: the smallest |indicator| over the run (metres)
// A relation's run under the amplitude criteria is a stretch on which the
// relation holds by at least its minimum margin (the indicator's sign taken
// with that margin as threshold): the sign run's smallest |indicator| is
// always at a crossing, near 0, and says nothing about how clearly it held.
#pragma once

#include <cstdint>
#include <optional>

#include "engine/kp/catalog.h"
#include "engine/kpg/phrase_runs.h"

namespace kpe {

// A maximal run of one nonzero sign in one column, with its amplitude.
struct AmplitudeRun {
  int8_t sign = 1;  // +1 or -1
  FrameRange frames;
  double amplitude = 0.0;
  bool operator==(const AmplitudeRun&) const = default;
};

// True for pp, pdp, lap and gvp (their indicator is a per-frame change).
bool is_differenced(PhraseType type);

// The runs of one column with their amplitudes, fed one frame at a time in
// order (a sequence may come in pieces, as RunTracker). For a differenced
// column the run's sign is the frame's KP class; for a relation it is the
// KP class where |indicator| >= `margin`, 0 elsewhere, so that margin 0
// gives exactly the KP classes' runs (an indicator compared in float with
// the extraction threshold would not: the class is taken in double, the
// indicator stored in float, and 1.00000001e-4 rounds below 1e-4).
// Runs of sign 0 are never returned.
class AmplitudeRunTracker {
 public:
  AmplitudeRunTracker(PhraseType type, double margin);
  // Frame `frame` (0 first, then each next one) has class `kp` and
  // indicator `indicator`: the run this frame ends, if any.
  std::optional<AmplitudeRun> feed(int64_t frame, int8_t kp, float indicator);
  // The run open at the end of a sequence of `frames` frames.
  std::optional<AmplitudeRun> finish(int64_t frames) const;

 private:
  int8_t sign_of(int8_t kp, float indicator) const;

  bool differenced_;
  double margin_;
  int8_t sign_ = 0;
  int64_t start_ = 0;
  double sum_ = 0.0;  // differenced: sum of the run's indicators
  double least_ = 0.0;  // relation: smallest |indicator| of the run
};

}  // namespace kpe
