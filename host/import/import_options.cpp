#include "host/import/import_options.h"

#include "engine/base/error.h"

namespace kpe {

ImportFormat import_format_from_id(const std::string& id) {
  if (id == "auto") return ImportFormat::automatic;
  if (id == "bvh") return ImportFormat::bvh;
  if (id == "humanml3d") return ImportFormat::humanml3d;
  if (id == "humanml3d-vecs") return ImportFormat::humanml3d_vecs;
  if (id == "amass") return ImportFormat::amass;
  if (id == "mdm") return ImportFormat::mdm;
  if (id == "npy") return ImportFormat::npy;
  throw Error("unknown import format '" + id + "' (expected auto, bvh, humanml3d, humanml3d-vecs, amass, mdm or npy)");
}

const char* import_format_id(ImportFormat format) {
  switch (format) {
    case ImportFormat::automatic: return "auto";
    case ImportFormat::bvh: return "bvh";
    case ImportFormat::humanml3d: return "humanml3d";
    case ImportFormat::humanml3d_vecs: return "humanml3d-vecs";
    case ImportFormat::amass: return "amass";
    case ImportFormat::mdm: return "mdm";
    case ImportFormat::npy: return "npy";
  }
  return "auto";
}

SourceFormat with_overrides(SourceFormat from_file, const ImportOptions& options) {
  if (options.fps) from_file.fps = *options.fps;
  if (options.up_axis) from_file.up = *options.up_axis;
  if (options.metres_per_unit) from_file.metres_per_unit = *options.metres_per_unit;
  return from_file;
}

}  // namespace kpe
