// Motion handed over from Python (one [T, J, 3] array, a ragged [F, J, 3]
// batch with offsets, a list of [T, J, 3] arrays, or a padded [B, T, J, 3]
// batch with lengths), at one rate or one per sequence, checked as a corpus
// file is (engine/motion/corpus_checks.h), and its extraction on a device:
// what kpe.extract and kpe.kpg.evaluate share.
#pragma once

#include <functional>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/kp/extract.h"
#include "engine/motion/conform.h"
#include "engine/motion/skeleton.h"
#include "host/python/bindings.h"

namespace kpe::python {

struct MotionOptions {
  std::string skeleton = "kp17";  // empty: the one of the joint count (skeleton_of_joint_count)
  py::object fps = py::float_(30.0);  // a number, or one per sequence
  std::string up_axis = "z";
  std::string units = "m";
};

struct MotionInput {
  // [F, J, 3]: the caller's array itself when it is C-contiguous float32,
  // else a converted copy (a list is concatenated into one).
  py::array_t<float, py::array::c_style> joints;
  std::vector<int64_t> offsets;     // [N + 1] source frames
  std::vector<int64_t> kp_offsets;  // [N + 1] frames at 30 fps
  std::vector<double> fps;          // [N] each sequence's rate, or empty: format.fps for all
  std::vector<std::string> names;   // [N]: the caller's, or "0", "1", ...
  const Skeleton* skeleton = nullptr;
  SourceFormat format;
  int num_joints = 0;

  int64_t kp_frames() const { return kp_offsets.back(); }
  int64_t sequences() const { return static_cast<int64_t>(names.size()); }
};

// With the GIL held. `offsets` may be None (one sequence, or a list's
// arrays), `lengths` None unless `joints` is a padded batch, `names` None
// or N strings. Errors are InputErrors "CONTEXT: ...".
MotionInput motion_input(const py::handle& joints, const py::handle& offsets, const py::handle& lengths,
                         const py::handle& names, const MotionOptions& options, const std::string& context);

// The settings of an extraction of `skeleton` motion.
ExtractSettings extract_settings(const Skeleton& skeleton, const std::string& profile, std::optional<double> threshold);

// Checks and conforms `input` into `out` ([kp_frames, 17, 3]: KP form, the
// joints its skeleton lacks 0). Call without the GIL.
void conform_input(const MotionInput& input, ThreadPool& pool, float* out, const std::string& context);

// Conforms (or, for input already in KP form, only checks) and extracts
// `input` on `device` into kp [kp_frames, 392] and, when not null,
// indicators; returns the name of the device that extracted. Call without the GIL. A Vulkan extractor is kept for the next
// call with the same device and settings (opening one costs far more than a
// small extraction), one call at a time on each; CPU extraction runs on
// `pool`, calls in parallel.
// `kp_form`, when set, sees the KP-form joints before they are extracted.
std::string extract_input(const MotionInput& input, const ExtractSettings& settings, const std::string& device,
                   ThreadPool& pool, int8_t* kp, float* indicators, const std::string& context,
                   const std::function<void(const MotionView&)>& kp_form = {});

}  // namespace kpe::python
