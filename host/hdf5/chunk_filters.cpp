#include "host/hdf5/chunk_filters.h"

#include <zlib.h>

#include "engine/base/error.h"

namespace kpe {

std::vector<uint8_t> zlib_compress(std::span<const uint8_t> data, int level) {
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::vector<uint8_t> out(size);
  const int status = compress2(out.data(), &size, data.data(), static_cast<uLong>(data.size()), level);
  if (status != Z_OK) throw Error("zlib compression failed (status " + std::to_string(status) + ")");
  out.resize(size);
  return out;
}

}  // namespace kpe
