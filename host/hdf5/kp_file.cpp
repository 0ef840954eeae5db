#include "host/hdf5/kp_file.h"

#include <string>

#include "engine/base/error.h"

namespace kpe {

std::string_view kp_compression_id(KpCompression c) {
  switch (c) {
    case KpCompression::none: return "none";
    case KpCompression::scaleoffset: return "scaleoffset";
    case KpCompression::scaleoffset_gzip: return "scaleoffset+gzip";
    case KpCompression::gzip: return "gzip";
  }
  return "none";
}

KpCompression kp_compression_from_id(std::string_view id) {
  for (KpCompression c : {KpCompression::none, KpCompression::scaleoffset,
                          KpCompression::scaleoffset_gzip, KpCompression::gzip})
    if (kp_compression_id(c) == id) return c;
  throw Error("unknown compression '" + std::string(id) +
              "' (expected none, scaleoffset, scaleoffset+gzip or gzip)");
}

}  // namespace kpe
