#include "engine/decode/latents.h"

#include <algorithm>
#include <cmath>

#include "engine/base/error.h"

namespace kpe::decode {

void check_latent_width(int64_t width, const DecoderConfig& c, const std::string& context) {
  if (width != c.d_model)
    throw InputError(context + ": /z has " + std::to_string(width) + " columns, the decoder's d_model is " +
                     std::to_string(c.d_model));
}

void check_latents(const Latents& l, const DecoderConfig& c, const std::string& context) {
  const int64_t n = l.count();
  check_latent_width(l.width, c, context);
  if (static_cast<int64_t>(l.z.size()) != n * l.width)
    throw InputError(context + ": /z has " + std::to_string(l.z.size() / std::max(l.width, 1)) + " rows for " +
                     std::to_string(n) + " lengths");
  for (int64_t i = 0; i < static_cast<int64_t>(l.z.size()); ++i)
    if (!std::isfinite(l.z[i]))
      throw InputError(context + ": /z row " + std::to_string(i / l.width) + " has a non-finite value");
  for (int64_t s = 0; s < n; ++s)
    if (l.lengths[s] < 1 || l.lengths[s] > c.max_length)
      throw InputError(context + ": /lengths[" + std::to_string(s) + "] is " + std::to_string(l.lengths[s]) +
                       ", outside 1.." + std::to_string(c.max_length) + " (the positional table)");
  if (!l.names.empty() && static_cast<int64_t>(l.names.size()) != n)
    throw InputError(context + ": /names has " + std::to_string(l.names.size()) + " entries for " +
                     std::to_string(n) + " latents");
  if (l.labels.empty()) return;
  if (c.num_classes == 0)
    throw InputError(context + ": /y is given but the decoder has no actionBiases (not class-conditional)");
  if (static_cast<int64_t>(l.labels.size()) != n)
    throw InputError(context + ": /y has " + std::to_string(l.labels.size()) + " labels for " + std::to_string(n) +
                     " latents");
  for (int64_t s = 0; s < n; ++s)
    if (l.labels[s] < 0 || l.labels[s] >= c.num_classes)
      throw InputError(context + ": /y[" + std::to_string(s) + "] is " + std::to_string(l.labels[s]) +
                       ", outside 0.." + std::to_string(c.num_classes - 1));
}

}  // namespace kpe::decode
