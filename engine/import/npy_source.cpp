// Generic joint arrays: .npy [T, J, 3] or [1, T, J, 3] (T2M-GPT writes the
// leading 1), and every such member of a .npz.
#include <optional>

#include "engine/base/checked_size.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/import/humanml3d_features.h"
#include "engine/import/mdm_results.h"
#include "engine/io/npy.h"
#include "engine/motion/skeleton.h"
#include "engine/import/npz_arrays.h"
#include "engine/import/source_readers.h"

namespace kpe {
namespace {

// The skeleton generic arrays of J joints are taken as without --skeleton.
std::string skeleton_of(int64_t joints, const std::string& where) {
  if (const Skeleton* s = skeleton_of_joint_count(joints)) return s->name;
  throw InputError(where + ": no skeleton has " + std::to_string(joints) + " joints (--skeleton names one)");
}

ImportedMotion motion_of(std::string name, const std::vector<int64_t>& shape, std::vector<float> data,
                         const ImportOptions& options, const std::string& skeleton, const std::string& where) {
  const bool batched = shape.size() == 4 && shape[0] == 1;
  if (!(shape.size() == 3 || batched) || shape.back() != 3)
    throw InputError(where + ": joints of shape " + shape_text(shape) + " (expected [T, J, 3] or [1, T, J, 3])");
  const std::optional<int> joints = checked_int(shape[shape.size() - 2]);
  if (!joints) throw InputError(where + ": joints of shape " + shape_text(shape) + ": more joints than kpe indexes");
  const bool from_count = options.skeleton.empty() && skeleton.empty();
  const std::string chosen = !options.skeleton.empty() ? options.skeleton
                             : !skeleton.empty()       ? skeleton
                                                       : skeleton_of(*joints, where);
  const SourceFormat format = chosen == kMdmSkeleton ? kMdmFormat : SourceFormat{kKpFps, UpAxis::z, 1.0};
  ImportedMotion motion = imported_motion(std::move(name), chosen, *joints, std::move(data),
                                          with_overrides(format, options), where);
  // An array says none of its skeleton, rate, axes or unit.
  const std::string skeleton_note = "arrays of " + std::to_string(*joints) + " joints taken as skeleton " + chosen +
                                    " (--skeleton sets it)";
  const std::string facts = assumed_facts(format, {.fps = true, .up = true, .units = true}, options);
  if (!facts.empty())
    motion.notes.push_back((from_count ? skeleton_note + ", " : chosen + " arrays taken as ") + facts);
  else if (from_count)
    motion.notes.push_back(skeleton_note);
  return motion;
}

}  // namespace

std::vector<ImportedMotion> read_npy_source(const SourceFile& file, const ImportOptions& options,
                                            const std::string& skeleton) {
  const std::string where = file.path.string();
  std::vector<ImportedMotion> out;
  if (lower_extension(file.path) == ".npz") {
    // As floats as they inflate: each member is held once, as the motion it becomes.
    read_npz_members<float>(file.path, [&](std::string member, NpyArray<float> array) {
      out.push_back(motion_of(file.name + "/" + member, array.shape, std::move(array.data), options, skeleton,
                              where + ": member " + shown_text(member)));
    });
    if (out.empty()) throw InputError(where + ": no numeric arrays");
    return out;
  }
  NpyArray<float> a = read_npy_file<float>(where);
  out.push_back(motion_of(file.name, a.shape, std::move(a.data), options, skeleton, where));
  return out;
}

}  // namespace kpe
