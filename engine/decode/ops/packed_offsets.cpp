#include "engine/decode/ops/packed_offsets.h"

#include <string>

#include "engine/base/error.h"

namespace kpe::decode {

void check_offsets(const char* op, std::span<const int64_t> offsets) {
  if (offsets.empty() || offsets[0] != 0)
    throw Error(std::string("decode ") + op + ": offsets must start with 0");
  for (size_t s = 1; s < offsets.size(); ++s)
    if (offsets[s] < offsets[s - 1])
      throw Error(std::string("decode ") + op + ": offsets decrease at sequence " + std::to_string(s - 1));
}

}  // namespace kpe::decode
