// HumanML3D motion features (new_joint_vecs, [T, 263]): denormalised with
// --mean/--std when given, then recovered to joints as HumanML3D's
// recover_from_ric does (20 fps, y up, metres).
#include "engine/import/humanml3d_features.h"
#include "engine/import/named_arrays.h"
#include "engine/io/npy.h"
#include "engine/import/mdm_results.h"
#include "engine/base/error.h"
#include "engine/import/source_readers.h"

namespace kpe {

std::vector<ImportedMotion> read_humanml3d_vecs_source(const SourceFile& file, const ImportOptions& options,
                                                       const std::vector<float>& mean,
                                                       const std::vector<float>& std) {
  const std::string where = file.path.string();
  NpyArray<float> features = read_npy_file<float>(where);
  if (features.shape.size() != 2 || features.shape[1] != kHumanml3dFeatureWidth)
    throw InputError(where + ": HumanML3D features of shape " + shape_text(features.shape) + " (expected [T, " +
                     std::to_string(kHumanml3dFeatureWidth) + "])");
  if (!mean.empty()) denormalize_features(features.data, kHumanml3dFeatureWidth, mean, std);
  std::vector<float> joints = recover_from_ric(features.data.data(), features.shape[0], kHumanml3dFeatureWidth);
  std::vector<ImportedMotion> out;
  out.push_back(imported_motion(file.name, kMdmSkeleton, kHumanml3dJoints, std::move(joints),
                                with_overrides(kMdmFormat, options), where));
  // Recovery gives y-up metres; the rate is HumanML3D's, which the file does not say.
  const std::string facts = assumed_facts(kMdmFormat, {.fps = true}, options);
  if (!facts.empty()) out.back().notes.push_back("HumanML3D features taken as " + facts);
  return out;
}

}  // namespace kpe
