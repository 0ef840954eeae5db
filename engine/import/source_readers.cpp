#include "engine/import/source_readers.h"

#include "engine/base/error.h"
#include "engine/import/humanml3d_features.h"
#include "engine/import/motion_file_extensions.h"
#include "engine/io/npy.h"
#include "engine/motion/skeleton.h"
#include "engine/import/body_model_file.h"

namespace kpe {
namespace {

// --mean or --std: one value per feature column.
std::vector<float> feature_statistics(const std::string& path) {
  NpyArray<float> a = read_npy_file<float>(path);
  if (a.shape.size() != 1 || a.shape[0] != kHumanml3dFeatureWidth)
    throw InputError(path + ": feature statistics of shape " + shape_text(a.shape) + " (expected [" +
                     std::to_string(kHumanml3dFeatureWidth) + "])");
  return std::move(a.data);
}

}  // namespace

std::vector<std::string> source_extensions(ImportFormat format) {
  switch (format) {
    case ImportFormat::bvh: return {".bvh"};
    case ImportFormat::humanml3d:
    case ImportFormat::humanml3d_vecs:
    case ImportFormat::mdm: return {".npy"};
    case ImportFormat::amass:
    case ImportFormat::npy: return {".npy", ".npz"};
    case ImportFormat::automatic: break;
  }
  return {kMotionFileExtensions.begin(), kMotionFileExtensions.end()};
}

SourceReader::SourceReader(const ImportOptions& options) : options_(options) {
  if (!options.skeleton.empty()) skeleton_by_name(options.skeleton);
  if (!options.map_file.empty()) map_ = read_joint_map(options.map_file);
  if (!options.body_model.empty()) body_model_.emplace(read_body_model_file(options.body_model));
  if (options.mean.empty() != options.std.empty()) throw Error("import: --mean and --std go together");
  if (!options.mean.empty()) {
    mean_ = feature_statistics(options.mean);
    std_ = feature_statistics(options.std);
  }
}

ImportFormat SourceReader::detect(const SourceFile& file) const {
  if (options_.format != ImportFormat::automatic) return options_.format;
  const std::string ext = lower_extension(file.path);
  if (ext == ".bvh") return ImportFormat::bvh;
  if (ext == ".npz") return ImportFormat::amass;
  if (ext != ".npy")
    throw InputError(file.path.string() + ": unknown motion format (expected .bvh, .npy or .npz; --format names one)");
  FileByteReader in(file.path.string());
  const NpyHeader header = read_npy_header(in);
  if (header.descr.find('O') != std::string::npos) return ImportFormat::mdm;
  const bool rows = header.shape.size() == 2;
  if ((rows && header.shape[1] == kHumanml3dFeatureWidth) || file.path.parent_path().filename() == "new_joint_vecs")
    return ImportFormat::humanml3d_vecs;
  if (rows && header.shape[1] == 322) return ImportFormat::amass;
  return ImportFormat::npy;
}

std::vector<ImportedMotion> SourceReader::read(const SourceFile& file) const {
  switch (detect(file)) {
    case ImportFormat::bvh: return read_bvh_source(file, options_, map_ ? &*map_ : nullptr);
    case ImportFormat::humanml3d: return read_npy_source(file, options_, "humanml3d");
    case ImportFormat::humanml3d_vecs: return read_humanml3d_vecs_source(file, options_, mean_, std_);
    case ImportFormat::amass: return read_smpl_source(file, options_, body_model_ ? &*body_model_ : nullptr);
    case ImportFormat::mdm: return read_mdm_source(file, options_);
    case ImportFormat::npy:
    case ImportFormat::automatic: break;
  }
  return read_npy_source(file, options_, "");
}

}  // namespace kpe
