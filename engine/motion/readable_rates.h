// The frame rates kpe reads from a file (a BVH's Frame Time, a KP file's
// fps): 0.001 to 10,000 frames per second. Real recordings are 20 to 480;
// beyond the range a rate is a damaged or crafted file (a Frame Time of
// 1e-320 s is an infinite rate, 1e-7 fps made an SVG time axis tick
// billions of seconds), and inside it every time kpe shows stays finite.
#pragma once

namespace kpe {

inline constexpr double kMinReadableFps = 1e-3;
inline constexpr double kMaxReadableFps = 1e4;

// False for NaN too.
constexpr bool is_readable_fps(double fps) { return fps >= kMinReadableFps && fps <= kMaxReadableFps; }

}  // namespace kpe
