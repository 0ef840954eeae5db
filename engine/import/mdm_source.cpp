// MDM's results.npy (a pickled dict, read by the restricted unpickler): every
// sample, cut to its length, with its prompt. Samples are named
// rep{r}/{i:05d}, below the file's own name when it was found in a folder.
#include "engine/import/mdm_results.h"
#include "engine/import/source_readers.h"

namespace kpe {

std::vector<ImportedMotion> read_mdm_source(const SourceFile& file, const ImportOptions& options) {
  const std::string where = file.path.string();
  const SourceFormat format = with_overrides(kMdmFormat, options);
  // results.npy says neither the rate nor the axes of its HumanML3D joints.
  const std::string facts = assumed_facts(kMdmFormat, {.fps = true, .up = true, .units = true}, options);
  std::vector<ImportedMotion> out;
  for (MdmSample& s : read_mdm_results(where)) {
    out.push_back(imported_motion(file.from_folder ? file.name + "/" + s.name : s.name, kMdmSkeleton,
                                  kHumanml3dJoints, std::move(s.joints), format, where));
    if (!s.text.empty()) out.back().captions.push_back(std::move(s.text));
    if (!facts.empty()) out.back().notes.push_back("MDM samples taken as HumanML3D joints: " + facts);
  }
  return out;
}

}  // namespace kpe
