// How `kpe import` reads its sources: the format and the facts a file may
// not carry itself (skeleton, rate, axes, units, joint map, body model).
#pragma once

#include <optional>
#include <string>

#include "engine/motion/conform.h"

namespace kpe {

enum class ImportFormat { automatic, bvh, humanml3d, humanml3d_vecs, amass, mdm, npy };

// "auto", "bvh", "humanml3d", "humanml3d-vecs", "amass", "mdm", "npy"; throws kpe::Error.
ImportFormat import_format_from_id(const std::string& id);
const char* import_format_id(ImportFormat format);  // the inverse

struct ImportOptions {
  ImportFormat format = ImportFormat::automatic;
  std::string skeleton;                    // --skeleton: the joints of generic arrays
  std::string map_file;                    // --map: BVH joint names -> KP joints
  std::string body_model;                  // --body-model: SMPL/SMPL+H/SMPL-X model .npz
  std::optional<double> fps;               // --fps: the source rate, overriding the file's
  std::optional<UpAxis> up_axis;           // --up-axis y|z, overriding the format's
  std::optional<double> metres_per_unit;   // --units or --scale, overriding the format's
  std::string mean, std;                   // --mean/--std: undo HumanML3D feature normalisation
};

// A file's own rate, axes and units with the options that override them.
SourceFormat with_overrides(SourceFormat from_file, const ImportOptions& options);

// Which of a format's rate, up axis and unit a reader takes without the
// file saying them (HumanML3D's 20 fps, BVH's y up, ...).
struct AssumedFacts {
  bool fps = false, up = false, units = false;
};

// What a reader takes `format` to be where the file does not say it and the
// options do not set it, for the note that says so: "20 fps, y up, metres
// (--fps, --up-axis, --units set them)"; empty when the options set all of it.
std::string assumed_facts(const SourceFormat& format, AssumedFacts assumed, const ImportOptions& options);

}  // namespace kpe
