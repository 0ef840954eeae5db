#include "engine/encode/encoder.h"

#include <cmath>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe::encode {

void batch_offsets(std::span<const int64_t> offsets, int64_t first, int64_t count, std::vector<int64_t>& out) {
  out.assign(offsets.begin() + first, offsets.begin() + first + count + 1);
  for (int64_t& o : out) o -= offsets[first];
}

void check_inputs(const EncodeBatch& b, const EncoderConfig& c, const std::string& context) {
  check_sequences(b.offsets, b.labels, c, context);
  const int64_t width = c.input_dim;
  if (static_cast<int64_t>(b.x.size()) != b.frames() * width)
    throw InputError(context + ": /x holds " + std::to_string(b.x.size()) + " values, but /offsets ends at " +
                     std::to_string(b.frames()) + " rows of " + std::to_string(width) + " (the encoder's input_dim)");
  for (size_t i = 0; i < b.x.size(); ++i)
    if (!std::isfinite(b.x[i]))
      throw InputError(context + ": /x row " + std::to_string(static_cast<int64_t>(i) / width) + " column " +
                       std::to_string(static_cast<int64_t>(i) % width) + " is not a finite number");
}

void check_sequences(std::span<const int64_t> offsets, std::span<const int64_t> labels, const EncoderConfig& c,
                     const std::string& context, std::span<const std::string> names) {
  if (offsets.empty() || offsets[0] != 0)
    throw InputError(context + ": /offsets must start at 0 (N + 1 entries for N sequences)");
  const int64_t n = static_cast<int64_t>(offsets.size()) - 1;
  for (int64_t s = 0; s < n; ++s) {
    // offsets[s] is 0 or was checked to grow: the difference cannot overflow.
    const int64_t frames = offsets[s + 1] > offsets[s] ? offsets[s + 1] - offsets[s] : 0;
    if (frames < 1 || frames > max_frames(c))
      throw InputError(context + ": sequence " +
                       (static_cast<int64_t>(names.size()) > s ? shown_text(names[s]) : std::to_string(s)) + " has " +
                       std::to_string(frames) +
                       " frames (/offsets[" + std::to_string(s) + "] " + std::to_string(offsets[s]) + " to " +
                       std::to_string(offsets[s + 1]) + "), outside 1.." + std::to_string(max_frames(c)) +
                       " (the positional table less the distribution tokens)");
  }
  if (c.num_classes == 0) {
    if (!labels.empty())
      throw InputError(context + ": /labels is given but the encoder is not class-conditional (they would be ignored)");
    return;
  }
  if (static_cast<int64_t>(labels.size()) != n)
    throw InputError(context + ": the encoder is class-conditional (actor, " + std::to_string(c.num_classes) +
                     " classes) and needs /labels, one per sequence; " +
                     (labels.empty() ? std::string("none are given")
                                     : std::to_string(labels.size()) + " are given for " + std::to_string(n)));
  for (int64_t s = 0; s < n; ++s)
    if (labels[s] < 0 || labels[s] >= c.num_classes)
      throw InputError(context + ": /labels[" + std::to_string(s) + "] is " + std::to_string(labels[s]) +
                       ", outside 0.." + std::to_string(c.num_classes - 1));
}

}  // namespace kpe::encode
