#include "host/hdf5/sequence_offsets.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {

void check_sequence_offsets(const std::string& context, std::span<const int64_t> offsets,
                            std::span<const std::string> names, int64_t frames,
                            const std::string& rows_item, int64_t min_frames) {
  if (offsets.empty())
    throw InputError(context + ": dataset '/offsets' is empty (it needs one entry more than '/names')");
  const size_t sequences = offsets.size() - 1;
  if (names.size() != sequences)
    throw InputError(context + ": dataset '/names' has " + std::to_string(names.size()) +
                     " entries but '/offsets' describes " + std::to_string(sequences) + " sequences");
  if (offsets.front() != 0)
    throw InputError(context + ": dataset '/offsets' must start at 0, not " +
                     std::to_string(offsets.front()));
  for (size_t n = 0; n < sequences; ++n) {
    const std::string sequence = context + ": sequence " + shown_text(names[n]);
    // Compared before subtracting: offsets near the int64 limits would
    // overflow into plausible lengths.
    if (offsets[n + 1] < offsets[n])
      throw InputError(sequence + ": dataset '/offsets' decreases (" + std::to_string(offsets[n]) +
                       " then " + std::to_string(offsets[n + 1]) + ")");
    if (offsets[n + 1] > frames)
      throw InputError(sequence + ": dataset '/offsets' entry " + std::to_string(offsets[n + 1]) +
                       " is beyond the " + std::to_string(frames) + " frames of '" + rows_item + "'");
    const int64_t length = offsets[n + 1] - offsets[n];
    if (length < min_frames)
      throw InputError(sequence + " has " + std::to_string(length) + " frame" +
                       (length == 1 ? "" : "s") + " (at least " + std::to_string(min_frames) +
                       " needed)");
  }
  if (offsets.back() != frames)
    throw InputError(context + ": dataset '/offsets' ends at " + std::to_string(offsets.back()) +
                     " but '" + rows_item + "' has " + std::to_string(frames) + " frames");
}

}  // namespace kpe
