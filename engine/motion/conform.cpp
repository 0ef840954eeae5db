#include "engine/motion/conform.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/base/error.h"
#include "engine/base/number_text.h"
#include "engine/base/shown_text.h"

namespace kpe {

UpAxis up_axis_from_id(std::string_view id) {
  if (id == "z" || id == "Z") return UpAxis::z;
  if (id == "y" || id == "Y") return UpAxis::y;
  throw InputError("unknown up_axis " + shown_text(id) + " (expected z or y)");
}

namespace {

struct UnitName {
  const char* id;
  double metres;
};
constexpr UnitName kUnits[] = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}};

}  // namespace

double metres_per_unit(std::string_view units) {
  for (const UnitName& u : kUnits)
    if (units == u.id) return u.metres;
  throw InputError("unknown units " + shown_text(units) + " (expected m, cm, mm or in)");
}

std::string_view units_id(double metres) {
  for (const UnitName& u : kUnits)
    if (metres == u.metres) return u.id;
  throw Error("no units of " + number_text(metres) + " m");
}

int64_t resampled_length(int64_t frames, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw InputError("fps " + number_text(fps) + " is not a positive number");
  if (frames <= 0) return 0;
  return static_cast<int64_t>(std::floor((frames - 1) * (30.0 / fps) + 1e-6)) + 1;
}

int64_t source_frame_before(int64_t frames, double fps, int64_t k) {
  // Source position of time k/30, in source frames.
  const double t = static_cast<double>(k) * fps / 30.0;
  return std::min<int64_t>(static_cast<int64_t>(std::floor(t)), frames - 1);
}

SourceSpan resample_source_span(int64_t frames, double fps, int64_t k0, int64_t k1) {
  if (k1 <= k0) return {0, 0};
  if (fps == kKpFps) return {k0, k1};
  return {source_frame_before(frames, fps, k0),
          std::min(source_frame_before(frames, fps, k1 - 1) + 1, frames - 1) + 1};
}

void resample_rows_into(const float* rows, int64_t first_row, int64_t frames, int width, double fps,
                        int64_t k0, int64_t k1, float* out) {
  for (int64_t k = k0; k < k1; ++k) {
    const double t = static_cast<double>(k) * fps / 30.0;
    const int64_t i0 = source_frame_before(frames, fps, k);
    const double w = std::min(1.0, std::max(0.0, t - static_cast<double>(i0)));
    const int64_t i1 = std::min<int64_t>(i0 + 1, frames - 1);
    const float* a = rows + (i0 - first_row) * width;
    const float* b = rows + (i1 - first_row) * width;
    float* dst = out + (k - k0) * width;
    for (int c = 0; c < width; ++c)
      dst[c] = static_cast<float>((1.0 - w) * a[c] + w * b[c]);
  }
}

std::vector<float> resample_to_kp_fps(const float* rows, int64_t frames, int width, double fps) {
  const int64_t out_frames = resampled_length(frames, fps);
  std::vector<float> out(static_cast<size_t>(out_frames) * width);
  resample_rows_into(rows, 0, frames, width, fps, 0, out_frames, out.data());
  return out;
}

namespace {

// Gathers the KP joints of `frames` frames into dst ([frames, 17, 3]),
// scaled to metres and rotated to z up; absent joints are 0.
void gather_scaled(const Skeleton& skeleton, const float* joints, int64_t frames, int num_joints,
                   const SourceFormat& format, float* dst) {
  const float scale = static_cast<float>(format.metres_per_unit);
  const bool y_up = format.up == UpAxis::y;
  for (int64_t f = 0; f < frames; ++f) {
    const float* src = joints + f * num_joints * 3;
    for (int j = 0; j < kNumJoints; ++j, dst += 3) {
      const int s = skeleton.kp_index[j];
      if (s < 0) {
        dst[0] = dst[1] = dst[2] = 0.0f;
        continue;
      }
      point_to_metres_z_up(src + 3 * s, scale, y_up, dst);
    }
  }
}

}  // namespace

void to_metres_z_up(std::span<float> points, const SourceFormat& format) {
  const float scale = static_cast<float>(format.metres_per_unit);
  const bool y_up = format.up == UpAxis::y;
  for (size_t i = 0; i + 3 <= points.size(); i += 3) point_to_metres_z_up(&points[i], scale, y_up, &points[i]);
}

void conform_frames_into(const Skeleton& skeleton, const float* joints, int64_t frames, int num_joints,
                         const SourceFormat& format, int64_t k0, int64_t k1, float* out) {
  if (!skeleton.accepts(num_joints))
    throw InputError("skeleton " + shown_text(skeleton.name) + " does not take " + std::to_string(num_joints) +
                     " joints per frame");
  constexpr int kWidth = kNumJoints * 3;
  if (conforms_frame_by_frame(format)) {
    gather_scaled(skeleton, joints, k1 - k0, num_joints, format, out);
    return;
  }
  const SourceSpan span = resample_source_span(frames, format.fps, k0, k1);
  std::vector<float> kp(static_cast<size_t>(span.end - span.first) * kWidth);
  gather_scaled(skeleton, joints, span.end - span.first, num_joints, format, kp.data());
  resample_rows_into(kp.data(), span.first, frames, kWidth, format.fps, k0, k1, out);
}

void conform_into(const Skeleton& skeleton, const float* joints, int64_t frames, int num_joints,
                  const SourceFormat& format, float* out) {
  conform_frames_into(skeleton, joints, frames, num_joints, format, 0, resampled_length(frames, format.fps), out);
}

std::vector<float> conform_sequence(const Skeleton& skeleton, const float* joints, int64_t frames,
                                    int num_joints, const SourceFormat& format) {
  std::vector<float> out(static_cast<size_t>(resampled_length(frames, format.fps)) * kNumJoints * 3);
  conform_into(skeleton, joints, frames, num_joints, format, out.data());
  return out;
}

}  // namespace kpe
