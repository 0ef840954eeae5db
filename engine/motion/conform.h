// Bringing source motion into KP form: the KP joints of a named skeleton,
// scaled to metres, rotated to z up and resampled to 30 fps.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "engine/motion/motion.h"
#include "engine/motion/skeleton.h"

namespace kpe {

enum class UpAxis { z, y };

struct SourceFormat {
  double fps = 30.0;
  UpAxis up = UpAxis::z;
  double metres_per_unit = 1.0;
};

UpAxis up_axis_from_id(std::string_view id);          // "z" or "y"; throws kpe::Error
double metres_per_unit(std::string_view units);       // "m", "cm", "mm", "in"; throws
std::string_view units_id(double metres_per_unit);    // and back

// One point from source units and axes to metres and z up. Y-up input is
// rotated by (x, y, z) -> (x, -z, y), which keeps handedness. `src` and
// `dst` may be the same point.
inline void point_to_metres_z_up(const float* src, float scale, bool y_up, float* dst) {
  const float x = src[0] * scale, y = src[1] * scale, z = src[2] * scale;
  dst[0] = x;
  dst[1] = y_up ? -z : y;
  dst[2] = y_up ? y : z;
}

// Every point of `points` ([n, 3]) to metres and z up in place, from the
// axes and units of `format` (its fps is not read).
void to_metres_z_up(std::span<float> points, const SourceFormat& format);

// Frames at times k/30 for k = 0 .. floor((T-1) * 30 / fps + 1e-6).
int64_t resampled_length(int64_t frames, double fps);

// Linear interpolation of [frames, width] rows at times k/30.
std::vector<float> resample_to_kp_fps(const float* rows, int64_t frames, int width, double fps);

// At 30 fps conformance maps every frame on its own (no resampling).
inline bool conforms_frame_by_frame(const SourceFormat& format) { return format.fps == kKpFps; }

// Source frames [first, end) of a `frames`-frame sequence at `fps` that KP
// frames [k0, k1) are interpolated from: what a piece of a long sequence
// must read to be conformed on its own.
struct SourceSpan {
  int64_t first = 0, end = 0;
};
SourceSpan resample_source_span(int64_t frames, double fps, int64_t k0, int64_t k1);
// The source frame at or before time k/30 (the first a KP frame k reads).
int64_t source_frame_before(int64_t frames, double fps, int64_t k);

// Output frames [k0, k1) of resample_to_kp_fps, bit for bit, into `out`
// ([k1 - k0, width]), from `rows` holding the source rows from `first_row`
// on (at least those of resample_source_span).
void resample_rows_into(const float* rows, int64_t first_row, int64_t frames, int width, double fps,
                        int64_t k0, int64_t k1, float* out);

// [T, num_joints, 3] source array -> [T30, 17, 3] KP joints written to `out`
// (room for resampled_length(T, fps) frames), each point converted by
// point_to_metres_z_up. At 30 fps the KP joints are gathered, scaled and
// rotated in one pass straight into `out` (the bulk-extraction case).
void conform_into(const Skeleton& skeleton, const float* joints, int64_t frames, int num_joints,
                  const SourceFormat& format, float* out);

// KP frames [k0, k1) of conform_into, bit for bit: `joints` holds the source
// frames from resample_source_span(frames, format.fps, k0, k1).first on, and
// `out` gets k1 - k0 frames. Pieces of a sequence conform independently.
void conform_frames_into(const Skeleton& skeleton, const float* joints, int64_t frames, int num_joints,
                         const SourceFormat& format, int64_t k0, int64_t k1, float* out);

// The same, as a new array.
std::vector<float> conform_sequence(const Skeleton& skeleton, const float* joints, int64_t frames,
                                    int num_joints, const SourceFormat& format);

}  // namespace kpe
