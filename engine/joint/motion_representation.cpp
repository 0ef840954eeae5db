#include "engine/joint/motion_representation.h"

#include <cmath>

#include "engine/base/error.h"

namespace kpe::joint {
namespace {

constexpr int kPelvis = index(Joint::pelvis);

// Below this horizontal length (metres) a left-right axis gives no facing.
constexpr double kMinAxisLength = 1e-6;

struct Rotation {
  double c, s;  // cos and sin of the angle, counter-clockwise about +z
  void apply(const double* v, double* out) const {
    out[0] = c * v[0] - s * v[1];
    out[1] = s * v[0] + c * v[1];
    out[2] = v[2];
  }
};

Rotation rotation_of(double angle) { return {std::cos(angle), std::sin(angle)}; }

// The horizontal left-right axis a - b, or false when it is too short.
bool horizontal_axis(const float* frame, Joint left, Joint right, const PresentJoints& present, double& x, double& y) {
  if (!present[index(left)] || !present[index(right)]) return false;
  x = double(frame[3 * index(left)]) - frame[3 * index(right)];
  y = double(frame[3 * index(left) + 1]) - frame[3 * index(right) + 1];
  return std::hypot(x, y) >= kMinAxisLength;
}

// "CONTEXT: sequence N: PROBLEM".
[[noreturn]] void refuse(const std::string& context, int64_t n, const std::string& problem) {
  throw InputError(context + ": sequence " + std::to_string(n) + ": " + problem);
}

// Offsets [N + 1] from 0, every sequence with at least one frame, ending at `frames`.
void check_offsets(std::span<const int64_t> offsets, int64_t frames, const std::string& what, const std::string& context) {
  if (offsets.empty() || offsets.front() != 0)
    throw InputError(context + ": " + what + " offsets must start at 0 (" + std::to_string(offsets.size()) + " given)");
  for (size_t n = 0; n + 1 < offsets.size(); ++n)
    if (offsets[n + 1] <= offsets[n])
      refuse(context, static_cast<int64_t>(n), "no frames (" + what + " offsets " + std::to_string(offsets[n]) + " to " +
                                                   std::to_string(offsets[n + 1]) + ")");
  if (offsets.back() != frames)
    throw InputError(context + ": " + what + " offsets end at frame " + std::to_string(offsets.back()) + ", but there are " +
                     std::to_string(frames) + " frames");
}

}  // namespace

Canonicalisation canonicalisation_of(const float* frame, const PresentJoints& present, const std::string& context) {
  double x = 0, y = 0;
  if (!horizontal_axis(frame, Joint::left_hip, Joint::right_hip, present, x, y) &&
      !horizontal_axis(frame, Joint::left_shoulder, Joint::right_shoulder, present, x, y))
    throw InputError(context + ": frame 0: the hips and the shoulders coincide in the horizontal plane, so the clip has no facing to canonicalise");
  // Facing = left axis x up: (x, y, 0) x (0, 0, 1) = (y, -x, 0); it is turned onto +y.
  const double facing = std::atan2(-x, y);
  Canonicalisation c;
  c.rotation = M_PI / 2 - facing;
  c.translation = {frame[3 * kPelvis], frame[3 * kPelvis + 1], 0.0};
  return c;
}

Canonicalisation encode_clip(const float* joints, int64_t kp_frames, const PresentJoints& present, float* features,
                             const std::string& context) {
  const Canonicalisation c = canonicalisation_of(joints, present, context);
  const Rotation r = rotation_of(c.rotation);
  for (int64_t f = 0; f < model_frames(kp_frames); ++f) {
    const float* frame = joints + f * kFrameStep * kNumJoints * 3;
    float* row = features + f * kFeatureDim;
    const double* t = c.translation.data();
    const double pelvis[3] = {frame[0] - t[0], frame[1] - t[1], double(frame[2]) - t[2]};
    double out[3];
    r.apply(pelvis, out);
    for (int k = 0; k < 3; ++k) row[k] = static_cast<float>(out[k]);
    for (int j = 1; j < kNumJoints; ++j) {
      const double rel[3] = {double(frame[3 * j]) - frame[0], double(frame[3 * j + 1]) - frame[1],
                             double(frame[3 * j + 2]) - frame[2]};
      r.apply(rel, out);
      for (int k = 0; k < 3; ++k) row[3 * j + k] = present[j] ? static_cast<float>(out[k]) : 0.0f;
    }
  }
  return c;
}

void decode_clip(const float* features, int64_t frames, const Canonicalisation& c, const PresentJoints& present,
                 float* joints) {
  const Rotation back = rotation_of(-c.rotation);
  for (int64_t f = 0; f < frames; ++f) {
    const float* row = features + f * kFeatureDim;
    float* frame = joints + f * kNumJoints * 3;
    for (int j = 0; j < kNumJoints; ++j) {
      if (!present[j]) {
        frame[3 * j] = frame[3 * j + 1] = frame[3 * j + 2] = 0.0f;
        continue;
      }
      double canonical[3];
      for (int k = 0; k < 3; ++k) canonical[k] = double(row[k]) + (j == kPelvis ? 0.0 : double(row[3 * j + k]));
      double out[3];
      back.apply(canonical, out);
      for (int k = 0; k < 3; ++k) frame[3 * j + k] = static_cast<float>(out[k] + c.translation[k]);
    }
  }
}

Representation motion_representation(std::span<const float> joints, std::span<const int64_t> kp_offsets,
                                     const PresentJoints& present, const std::string& context) {
  constexpr size_t kFrameValues = kNumJoints * 3;
  if (joints.size() % kFrameValues != 0)
    throw InputError(context + ": joints must be [frames, 17, 3] (" + std::to_string(joints.size()) + " values given)");
  check_offsets(kp_offsets, static_cast<int64_t>(joints.size() / kFrameValues), "joints'", context);
  Representation r;
  const int64_t sequences = static_cast<int64_t>(kp_offsets.size()) - 1;
  r.offsets.assign(1, 0);
  for (int64_t n = 0; n < sequences; ++n) r.offsets.push_back(r.offsets.back() + model_frames(kp_offsets[n + 1] - kp_offsets[n]));
  r.features.resize(static_cast<size_t>(r.offsets.back()) * kFeatureDim);
  r.canonicalisations.resize(static_cast<size_t>(sequences));
  for (int64_t n = 0; n < sequences; ++n)
    r.canonicalisations[n] = encode_clip(joints.data() + kp_offsets[n] * kFrameValues, kp_offsets[n + 1] - kp_offsets[n],
                                         present, r.features.data() + r.offsets[n] * kFeatureDim,
                                         context + ": sequence " + std::to_string(n));
  return r;
}

std::vector<float> joints_from_representation(std::span<const float> features, std::span<const int64_t> offsets,
                                              std::span<const Canonicalisation> canonicalisations,
                                              const PresentJoints& present, const std::string& context) {
  if (features.size() % kFeatureDim != 0)
    throw InputError(context + ": features must be [frames, " + std::to_string(kFeatureDim) + "] (" +
                     std::to_string(features.size()) + " values given)");
  check_offsets(offsets, static_cast<int64_t>(features.size() / kFeatureDim), "features'", context);
  const size_t sequences = offsets.size() - 1;
  if (canonicalisations.size() != sequences)
    throw InputError(context + ": " + std::to_string(canonicalisations.size()) + " canonicalisations for " +
                     std::to_string(sequences) + " sequences");
  for (size_t n = 0; n < sequences; ++n)
    if (!std::isfinite(canonicalisations[n].rotation) || !std::isfinite(canonicalisations[n].translation[0]) ||
        !std::isfinite(canonicalisations[n].translation[1]) || !std::isfinite(canonicalisations[n].translation[2]))
      refuse(context, static_cast<int64_t>(n), "its rotation or translation is not finite");
  std::vector<float> joints(static_cast<size_t>(offsets.back()) * kNumJoints * 3);
  for (size_t n = 0; n < sequences; ++n)
    decode_clip(features.data() + offsets[n] * kFeatureDim, offsets[n + 1] - offsets[n], canonicalisations[n], present,
                joints.data() + offsets[n] * kNumJoints * 3);
  return joints;
}

}  // namespace kpe::joint
