// The checks a KP file's content passes as KpReader opens and reads it, so
// that what a crafted file holds cannot become nonsense downstream: a rate
// of NaN, 0 or -1 printed "nan-nan s" in descriptions, 1e-7 fps made the
// SVG's time axis tick billions of seconds, and a class of 5 in /kp was read
// as a sign. Errors are InputErrors naming the file and the item.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace kpe {

// "PATH: attribute 'fps' is nan; a KP file's rate must be from 0.001 to
// 10000 fps" (engine/motion/readable_rates.h).
void check_kp_fps(const std::string& path, double fps);

// `rows` ([N, width], row-major) are rows from `first_row` on of '/kp': each
// must be a class, -1, 0 or 1 ("PATH: dataset '/kp' row R column C: value 5
// is not a class (-1, 0 or 1)"). A branch-free pass that vectorises, so the
// check costs little next to reading the rows.
void check_kp_classes(const std::string& path, std::span<const int8_t> rows, int64_t first_row, int width);

}  // namespace kpe
