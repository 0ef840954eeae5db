#include "engine/import/import_options.h"

#include <vector>

#include "engine/base/error.h"
#include "engine/base/number_text.h"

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

std::string assumed_facts(const SourceFormat& format, AssumedFacts assumed, const ImportOptions& options) {
  std::vector<std::string> facts, setters;
  if (assumed.fps && !options.fps) {
    facts.push_back(number_text(format.fps) + " fps");
    setters.push_back("--fps");
  }
  if (assumed.up && !options.up_axis) {
    facts.push_back(format.up == UpAxis::y ? "y up" : "z up");
    setters.push_back("--up-axis");
  }
  if (assumed.units && !options.metres_per_unit) {
    facts.push_back(format.metres_per_unit == 1.0 ? "metres" : number_text(format.metres_per_unit) + " m per unit");
    setters.push_back("--units");
  }
  if (facts.empty()) return "";
  std::string text, options_text;
  for (size_t i = 0; i < facts.size(); ++i) {
    text += (i ? ", " : "") + facts[i];
    options_text += (i ? ", " : "") + setters[i];
  }
  return text + " (" + options_text + (setters.size() == 1 ? " sets it)" : " set them)");
}

}  // namespace kpe
