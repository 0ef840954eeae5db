// A corpus sequence's standing height (standing_height: its first
// kHeightFrames KP frames), the scale of the amplitude minimums, from the
// KP-form joints of its first piece. A long sequence may start in what is
// left of a batch, with fewer frames than that: its first frames are then
// read again on their own, so that the height (and so what counts) does not
// depend on where the batches end. kpg eval, describe and find measure it
// alike.
#pragma once

#include <cstdint>

#include "host/hdf5/corpus_file.h"

namespace kpe {

// `first_joints`: the first `first_frames` KP frames of sequence `n` of
// `reader` ([first_frames, 17, 3]). Not to be called while another thread
// reads from `reader`.
double sequence_height(const CorpusReader& reader, int64_t n, const float* first_joints, int64_t first_frames);

}  // namespace kpe
