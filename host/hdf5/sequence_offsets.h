// The checks every ragged file (corpus or KP) makes of its /offsets against
// its /names and its row count, with messages naming the file and sequence.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace kpe {

// offsets [N + 1] must start at 0, never decrease nor pass `frames` (checked
// by comparison, so that values near the int64 limits cannot overflow into
// plausible lengths), give each sequence at least `min_frames` rows and end
// at `frames` (the rows of `rows_item`, e.g. "/joints"); names must have N
// entries.
void check_sequence_offsets(const std::string& context, std::span<const int64_t> offsets,
                            std::span<const std::string> names, int64_t frames,
                            const std::string& rows_item, int64_t min_frames);

}  // namespace kpe
