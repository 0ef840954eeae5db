// The rows of a KP timeline: which phrases it draws and in what order, every
// phrase with a run of min_run frames (the sign rule). The viewer of `kpe
// view` draws them, and `describe --svg` under --criterion sign.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/describe/kp_timeline_svg.h"
#include "engine/kpg/phrase_runs.h"

namespace kpe {

// The rows of one phrase type, by column.
struct TimelineRowGroup {
  PhraseType type = PhraseType::pp;
  std::vector<int> columns;
};

// A phrase is a row when the skeleton has it (`available`: kNumPhrases
// entries or empty) and one of `timelines` has a run of it of at least
// `min_run` frames (0: every available phrase), so that a clip's picture
// shows what happens in it; several timelines (a motion and its decoded
// form) share their rows. Groups in type order, empty ones left out, rows
// in catalog order.
std::vector<TimelineRowGroup> timeline_rows(std::span<const KpTimeline* const> timelines, const Catalog& catalog,
                                            std::span<const uint8_t> available, int min_run);

// Each group's rows by `key[column]`, largest first; ties keep their order.
void order_rows(std::vector<TimelineRowGroup>& groups, std::span<const double> key);

// The key of order_rows that puts the largest run first: for each column,
// the largest amplitude (engine/kpg/run_amplitude.h, margin 0: the runs
// of the KP classes) of its runs of at least `min_run` frames, 0 without
// one. Amplitudes of different types differ in unit (metres, radians):
// they are compared within a type only. `indicators`: [seq.frames,
// kNumPhrases].
std::vector<double> largest_run_amplitudes(const KpSequence& seq, const float* indicators, const Catalog& catalog,
                                           int min_run);

}  // namespace kpe
