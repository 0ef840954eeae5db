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

}  // namespace kpe
