// BVH motion files: the joint hierarchy (ROOT, JOINT, End Site, OFFSET,
// CHANNELS) and the MOTION block, read once into a buffer and parsed with
// std::from_chars. Any error is a kpe::InputError naming the file, the line
// and the item.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace kpe {

enum class BvhChannel : uint8_t { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

struct BvhJoint {
  std::string name;  // an End Site is named after its parent: "Head_End"
  int parent = -1;   // -1 for a ROOT; parents come before their children
  std::array<float, 3> offset{};
  // In file order: the rotations compose in this order. Empty for End Sites,
  // else 3 rotations, or 3 positions and 3 rotations.
  std::vector<BvhChannel> channels;
  int first_column = 0;  // column of channels[0] in a frame row
  bool end_site = false;
};

struct BvhMotion {
  std::vector<BvhJoint> joints;  // in file order
  int columns = 0;               // channels per frame
  int64_t frames = 0;
  double frame_time = 0.0;       // seconds, as written
  double fps = 0.0;              // see fps_from_frame_time
  std::vector<float> values;     // [frames, columns], positions in file units, angles in degrees

  const float* frame(int64_t t) const { return values.data() + t * columns; }
  std::vector<std::string> joint_names() const;
};

// 1 / frame_time, taken as the whole number when within 0.01% of one (files
// write 1/30 s as 0.0333333).
double fps_from_frame_time(double frame_time);

// `file` names the source in error messages.
BvhMotion parse_bvh(std::string_view text, std::string_view file);
// The most a BVH file may hold: 2 GiB (the text is held whole while it is
// parsed; motion capture takes megabytes).
inline constexpr uint64_t kMaxBvhFileBytes = uint64_t{2} << 30;
// parse_bvh of a file read within read_whole_file's bounds.
BvhMotion read_bvh(const std::filesystem::path& path);

}  // namespace kpe
