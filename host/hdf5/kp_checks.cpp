#include "host/hdf5/kp_checks.h"

#include <algorithm>

#include "engine/base/error.h"
#include "engine/base/number_text.h"
#include "engine/motion/readable_rates.h"

namespace kpe {

void check_kp_fps(const std::string& path, double fps) {
  if (!is_readable_fps(fps))  // NaN fails too
    throw InputError(path + ": attribute 'fps' is " + number_text(fps) + "; a KP file's rate must be from " +
                     number_text(kMinReadableFps) + " to " + number_text(kMaxReadableFps) + " fps");
}

void check_kp_classes(const std::string& path, std::span<const int8_t> rows, int64_t first_row, int width) {
  constexpr size_t kBlock = 4096;
  for (size_t start = 0; start < rows.size(); start += kBlock) {
    const size_t end = std::min(rows.size(), start + kBlock);
    // -1, 0 and 1 map to 0, 1 and 2 as unsigned bytes; anything else above.
    uint8_t bad = 0;
    for (size_t i = start; i < end; ++i) bad |= static_cast<uint8_t>(static_cast<uint8_t>(rows[i] + 1) > 2);
    if (!bad) continue;
    for (size_t i = start; i < end; ++i)
      if (rows[i] < -1 || rows[i] > 1)
        throw InputError(path + ": dataset '/kp' row " + std::to_string(first_row + static_cast<int64_t>(i) / width) +
                         " column " + std::to_string(static_cast<int64_t>(i) % width) + ": value " +
                         std::to_string(rows[i]) + " is not a class (-1, 0 or 1)");
  }
}

}  // namespace kpe
