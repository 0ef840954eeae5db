// BVH files: parse, forward kinematics, the KP joints by name (or --map),
// units from --units/--scale or guessed from the skeleton's height. BVH
// skeletons are y up.
#include <cstdio>

#include "engine/import/bvh_fk.h"
#include "engine/import/bvh_parser.h"
#include "engine/import/bvh_units.h"
#include "engine/import/source_readers.h"

namespace kpe {

std::vector<ImportedMotion> read_bvh_source(const SourceFile& file, const ImportOptions& options,
                                            const JointMap* map) {
  const std::string where = file.path.string();
  const BvhMotion motion = read_bvh(file.path);
  const std::vector<std::string> names = motion.joint_names();
  const KpSelection selection = select_kp_joints(map ? *map : joint_map_by_name(names, where), names, where);
  std::vector<float> kp = bvh_joint_positions(motion, selection.source_index);
  SourceFormat format{motion.fps, UpAxis::y, 1.0};
  std::vector<std::string> notes;
  if (!options.metres_per_unit) {
    const UnitGuess guess = guess_units(bvh_standing_height(motion, selection));
    format.metres_per_unit = guess.metres_per_unit;
    char note[160];
    std::snprintf(note, sizeof note, "BVH units guessed as %.*s (%g m per unit) from the skeleton's height; "
                  "--units or --scale sets them", static_cast<int>(guess.unit.size()), guess.unit.data(),
                  guess.metres_per_unit);
    notes.push_back(note);
  }
  // Frame Time gives the rate; nothing in a BVH file gives its up axis.
  if (const std::string facts = assumed_facts(format, {.up = true}, options); !facts.empty())
    notes.push_back("BVH files taken as " + facts);
  const int joints = static_cast<int>(selection.source_index.size());
  std::vector<ImportedMotion> out;
  out.push_back(imported_motion(file.name, selection.skeleton->name, joints, std::move(kp),
                                with_overrides(format, options), where));
  out.back().notes = std::move(notes);
  return out;
}

}  // namespace kpe
