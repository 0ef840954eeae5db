#include "host/hdf5/corpus_checks.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "engine/motion/conform.h"

namespace kpe {
namespace {

std::string joined(const std::vector<int>& values) {
  std::string out;
  for (int v : values) out += (out.empty() ? "" : " or ") + std::to_string(v);
  return out;
}

std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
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
    throw InputError(context + ": dataset '/fps': sequence '" + name +
                     "': fps must be a positive number, not " + number_text(fps));
}

void check_joint_count(const std::string& context, const Skeleton& skeleton, int64_t joints) {
  if (!skeleton.accepts(static_cast<int>(joints)))
    throw InputError(context + ": dataset '/joints' has " + std::to_string(joints) +
                     " joints per frame, which skeleton '" + skeleton.name +
                     "' does not take (it takes " + joined(skeleton.joint_counts) + ")");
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
    std::ostringstream resampled;
    resampled << std::fixed << std::setprecision(0) << std::floor((frames - 1) * (kKpFps / fps) + 1e-6) + 1;
    throw InputError(context + ": sequence '" + name + "': fps " + number_text(fps) +
                     " is below the lowest rate accepted, " + number_text(kMinSourceFps) +
                     " fps: resampling its " + std::to_string(frames) + " frames to 30 fps would make " +
                     resampled.str());
  }
  const int64_t length = resampled_length(frames, fps);
  if (length < 2)
    throw InputError(context + ": sequence '" + name + "': " + std::to_string(length) +
                     " frame(s) at 30 fps; Kinematic Phrases need at least 2");
  return length;
}

// Tests the exponent bits in blocks, which vectorises, and looks closer only
// at a bad block.
size_t first_non_finite(std::span<const float> values) {
  constexpr size_t kBlock = 4096;
  for (size_t start = 0; start < values.size(); start += kBlock) {
    const size_t end = std::min(values.size(), start + kBlock);
    uint32_t bad = 0;
    for (size_t i = start; i < end; ++i) {
      uint32_t bits;
      std::memcpy(&bits, &values[i], sizeof bits);
      bad |= (bits & 0x7f800000u) == 0x7f800000u;
    }
    if (bad)
      for (size_t i = start; i < end; ++i)
        if (!std::isfinite(values[i])) return i;
  }
  return values.size();
}

void throw_non_finite(const std::string& context, const std::string& name, int64_t frame,
                      int64_t joint) {
  throw InputError(context + ": sequence '" + name + "' frame " + std::to_string(frame) +
                   " joint " + std::to_string(joint) + ": non-finite coordinate");
}

}  // namespace kpe
