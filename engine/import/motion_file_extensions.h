// The motion files `kpe import` recognises by their extension (its folder
// walk and --format auto), in one place: the import's, and the hint of a
// command given one where it wants a corpus ("clip.bvh: not an HDF5 file
// (kpe import makes a motion corpus of it ...)").
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <string>
#include <string_view>

namespace kpe {

inline constexpr std::array<std::string_view, 3> kMotionFileExtensions{".bvh", ".npy", ".npz"};

// Whether `path` ends in one of them, in any case ("Walk.BVH").
inline bool has_motion_file_extension(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  return std::any_of(kMotionFileExtensions.begin(), kMotionFileExtensions.end(), [&ext](std::string_view known) {
    return std::equal(ext.begin(), ext.end(), known.begin(), known.end(),
                      [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
  });
}

}  // namespace kpe
