// How busy a motion is: the fraction of its available dynamic phrases (PP,
// PDP, LAP, GVP) that have a run (phrase_runs.h) of either sign. Reported
// next to KPG accuracy, because accuracy alone rewards restless motion:
// jitter that flips every dynamic phrase back and forth hits many prompts.
#pragma once

#include <cstdint>
#include <span>

#include "engine/kpg/phrase_runs.h"

namespace kpe {

// `available` has kNumPhrases entries (all available when empty). 0 when no
// dynamic phrase is available.
double motion_activity(const KpSequence& seq, const Catalog& catalog,
                       std::span<const uint8_t> available, int min_run);

}  // namespace kpe
