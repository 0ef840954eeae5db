// MDM's generated motions (`results.npy`, written by its sample scripts with
// np.save of a dict): `motion` float [N, 22, 3, T] HumanML3D joints, `text`
// N prompts, `lengths` [N] frames of each, `num_samples`, `num_repetitions`;
// N = num_repetitions * num_samples, sample index = repetition *
// num_samples + i.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/import/humanml3d_features.h"
#include "engine/io/pickle.h"
#include "engine/motion/conform.h"

namespace kpe {

// One generated motion in its source form: HumanML3D joints [frames, 22, 3],
// metres, y up, 20 fps (skeleton `humanml3d`).
struct MdmSample {
  std::string name;  // rep{r}/{i:05d}
  std::string text;
  int64_t frames = 0;
  std::vector<float> joints;
};

inline constexpr const char* kMdmSkeleton = "humanml3d";
inline const SourceFormat kMdmFormat{kHumanml3dFps, UpAxis::y, 1.0};

// The samples of the dict read from `source` (which names it in messages).
// Throws kpe::InputError for a missing key, a wrong shape or type, a length
// above T or below 2, a count that is not num_repetitions * num_samples, a
// prompt a corpus cannot hold as a caption (caption_problem).
std::vector<MdmSample> mdm_samples(const PickleValue& results, const std::string& source);

// read_npy_pickle then mdm_samples.
std::vector<MdmSample> read_mdm_results(const std::string& path);

}  // namespace kpe
