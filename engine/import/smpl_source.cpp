// SMPL-family parameter sequences (AMASS SMPL+H and SMPL-X stage II .npz,
// Motion-X smplx_322 .npy) posed through the --body-model file.
#include "engine/base/error.h"
#include "engine/import/smpl_sequences.h"
#include "engine/io/npy.h"
#include "engine/import/npz_arrays.h"
#include "engine/import/source_readers.h"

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
  const SmplSequence sequence = read_smpl_sequence(arrays, where);
  PosedSequence posed = pose_smpl_sequence(*model, sequence);
  const SourceFormat format{posed.fps, posed.up, 1.0};
  std::vector<ImportedMotion> out;
  out.push_back(imported_motion(file.name, posed.skeleton, posed.num_joints, std::move(posed.joints),
                                with_overrides(format, options), where));
  out.back().notes = std::move(posed.notes);
  // The body model gives metres; AMASS files give their rate, Motion-X's
  // smplx_322 not; neither gives its up axis.
  const bool motionx = sequence.layout == SmplSequenceLayout::motionx_smplx322;
  if (const std::string facts = assumed_facts(format, {.fps = motionx, .up = true}, options); !facts.empty())
    out.back().notes.push_back(std::string(motionx ? "Motion-X" : "AMASS") + " parameters taken as " + facts);
  return out;
}

}  // namespace kpe
