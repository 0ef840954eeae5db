#include "engine/motion/corpus_checks.h"

#include <algorithm>
#include <cmath>

#include "engine/base/number_text.h"
#include "engine/base/shown_text.h"
#include "engine/motion/conform.h"

namespace kpe {
namespace {

std::string joined(const std::vector<int>& values) {
  std::string out;
  for (int v : values) out += (out.empty() ? "" : " or ") + std::to_string(v);
  return out;
}

bool positive_finite(double fps) { return fps > 0 && std::isfinite(fps); }

}  // namespace

void check_fps(const std::string& context, double fps) {
  if (!positive_finite(fps))
    throw InputError(context + ": attribute 'fps' must be a positive number, not " +
                     number_text(fps));
}

void check_sequence_fps(const std::string& context, const std::string& name, double fps) {
  if (!positive_finite(fps))
    throw InputError(context + ": dataset '/fps': sequence " + shown_text(name) +
                     ": fps must be a positive number, not " + number_text(fps));
}

void check_joint_count(const std::string& context, const Skeleton& skeleton, int64_t joints) {
  if (!skeleton.accepts(static_cast<int>(joints)))
    throw InputError(context + ": dataset '/joints' has " + std::to_string(joints) +
                     " joints per frame, which skeleton " + shown_text(skeleton.name) +
                     " does not take (it takes " + joined(skeleton.joint_counts) + ")");
}

void check_entry_count(const std::string& context, const std::string& dataset, size_t entries,
                       size_t names) {
  if (entries != names)
    throw InputError(context + ": dataset '" + dataset + "' has " + std::to_string(entries) +
                     " entries but '/names' has " + std::to_string(names));
}

int64_t checked_kp_length(const std::string& context, const std::string& name, int64_t frames,
                          double fps) {
  if (fps < kMinSourceFps) {
    // resampled_length's count, in a double: it may be beyond int64.
    const double resampled = std::floor((frames - 1) * (kKpFps / fps) + 1e-6) + 1;
    throw InputError(context + ": sequence " + shown_text(name) + ": fps " + number_text(fps) +
                     " is below the lowest rate accepted, " + number_text(kMinSourceFps) +
                     " fps: resampling its " + std::to_string(frames) + " frames to 30 fps would make " +
                     count_text(resampled));
  }
  const int64_t length = resampled_length(frames, fps);
  if (length < 2)
    throw InputError(context + ": sequence " + shown_text(name) + ": " + std::to_string(length) +
                     " frame(s) at 30 fps; Kinematic Phrases need at least 2");
  return length;
}

// Tests blocks with a branch-free compare, which vectorises, and looks
// closer only at a bad block. NaN fails the compare too.
size_t first_bad_coordinate(std::span<const float> values, double metres_per_unit) {
  constexpr size_t kBlock = 4096;
  const auto limit = static_cast<float>(kMaxCoordinateMetres / metres_per_unit);
  for (size_t start = 0; start < values.size(); start += kBlock) {
    const size_t end = std::min(values.size(), start + kBlock);
    bool bad = false;
    for (size_t i = start; i < end; ++i) bad |= !(std::fabs(values[i]) <= limit);
    if (bad)
      for (size_t i = start; i < end; ++i)
        if (!(std::fabs(values[i]) <= limit)) return i;
  }
  return values.size();
}

std::string bad_coordinate_problem(float value, double metres_per_unit) {
  if (!std::isfinite(value)) return "non-finite coordinate";
  return "coordinate " + number_text(value) + " (" + number_text(value * metres_per_unit) +
         " m) is beyond the " + number_text(kMaxCoordinateMetres / 1000) + " km kpe accepts";
}

void throw_bad_coordinate(const std::string& context, const std::string& name, int64_t frame,
                          int64_t joint, float value, double metres_per_unit) {
  throw InputError(context + ": sequence " + shown_text(name) + " frame " + std::to_string(frame) +
                   " joint " + std::to_string(joint) + ": " +
                   bad_coordinate_problem(value, metres_per_unit));
}

void check_coordinate_frames(const std::string& context, const std::string& name, int64_t first_frame,
                             int num_joints, double metres_per_unit, std::span<const float> values) {
  const size_t bad = first_bad_coordinate(values, metres_per_unit);
  if (bad == values.size()) return;
  throw_bad_coordinate(context, name, first_frame + static_cast<int64_t>(bad / (num_joints * 3)),
                       static_cast<int64_t>(bad / 3) % num_joints, values[bad], metres_per_unit);
}

}  // namespace kpe
