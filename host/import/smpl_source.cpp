// SMPL-family parameter sequences (AMASS SMPL+H and SMPL-X stage II .npz,
// Motion-X smplx_322 .npy) posed through the --body-model file.
#include "engine/base/error.h"
#include "engine/import/smpl_sequences.h"
#include "engine/io/npy.h"
#include "host/import/npz_arrays.h"
#include "host/import/source_readers.h"

namespace kpe {

std::vector<ImportedMotion> read_smpl_source(const SourceFile& file, const ImportOptions& options,
                                             const BodyModel* model) {
  const std::string where = file.path.string();
  if (!model) throw InputError(where + ": SMPL-family parameters need a body model (--body-model MODEL.npz)");
  NamedArrays arrays;
  if (lower_extension(file.path) == ".npz") {
    arrays = read_npz_arrays(file.path);
  } else {
    NpyArray<double> a = read_npy_file<double>(where);
    arrays["smplx_322"] = Array{std::move(a.shape), std::move(a.data)};
  }
  PosedSequence posed = pose_smpl_sequence(*model, read_smpl_sequence(arrays, where));
  std::vector<ImportedMotion> out;
  out.push_back(imported_motion(file.name, posed.skeleton, posed.num_joints, std::move(posed.joints),
                                with_overrides({posed.fps, posed.up, 1.0}, options), where));
  out.back().notes = std::move(posed.notes);
  return out;
}

}  // namespace kpe
