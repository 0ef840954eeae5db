// Format readers: one source file -> its motions in metres and z up. Each
// format lives in a file of its own (bvh_source.cpp, ...); this is where the
// format of a file is decided and where what every file of an import shares
// (the joint map, the body model, the feature statistics) is loaded once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/import/body_model.h"
#include "engine/import/joint_map.h"
#include "engine/import/import_options.h"
#include "engine/import/imported_motion.h"
#include "engine/import/source_files.h"

namespace kpe {

// The extensions a folder walk picks up for `format` (".bvh", ".npy", ...).
std::vector<std::string> source_extensions(ImportFormat format);

class SourceReader {
 public:
  // Loads --map, --body-model and --mean/--std and checks --skeleton:
  // kpe::Error or InputError naming the option's file before any source is
  // read.
  explicit SourceReader(const ImportOptions& options);

  // Reads `file` as options.format, or, for auto, as its extension, folder
  // and header say: .bvh BVH; .npz AMASS/SMPL-X; .npy a pickle (MDM), [T,
  // 263] or a new_joint_vecs folder (HumanML3D features), [T, 322]
  // (Motion-X), else joints. Safe to call from several threads. Throws
  // kpe::InputError naming the file and the problem.
  std::vector<ImportedMotion> read(const SourceFile& file) const;

 private:
  ImportFormat detect(const SourceFile& file) const;

  ImportOptions options_;
  std::optional<JointMap> map_;
  std::optional<BodyModel> body_model_;
  std::vector<float> mean_, std_;
};

// The readers, one per format, each a thin adapter over the engine's
// decoders (file.name is the motion's corpus name).
std::vector<ImportedMotion> read_bvh_source(const SourceFile& file, const ImportOptions& options,
                                            const JointMap* map);
// HumanML3D new_joint_vecs [T, 263], denormalised when `mean` is not empty.
std::vector<ImportedMotion> read_humanml3d_vecs_source(const SourceFile& file, const ImportOptions& options,
                                                       const std::vector<float>& mean,
                                                       const std::vector<float>& std);
// Joints [T, J, 3] or [1, T, J, 3] in a .npy, or every such member of a
// .npz (named NAME/MEMBER). The skeleton is options.skeleton, else
// `skeleton`, else the one J says; humanml3d joints are 20 fps and y up,
// others 30 fps and z up, unless the options say otherwise. What the
// options do not set is a note (ImportedMotion::notes), as in every reader.
std::vector<ImportedMotion> read_npy_source(const SourceFile& file, const ImportOptions& options,
                                            const std::string& skeleton);
std::vector<ImportedMotion> read_mdm_source(const SourceFile& file, const ImportOptions& options);
// AMASS SMPL+H, SMPL-X stage II (.npz) and Motion-X smplx_322 (.npy).
std::vector<ImportedMotion> read_smpl_source(const SourceFile& file, const ImportOptions& options,
                                             const BodyModel* model);

}  // namespace kpe
