// Which source joint is each KP joint: built in for the common mocap
// namings, or read from a map file for any other skeleton.
//
// Map file format (UTF-8 text, one assignment a line):
//
//   # comment, to the end of the line
//   left_wrist = L_Hand
//
// The left side is a KP joint id (engine/motion/joints.h: pelvis, left_hip,
// ..., left_eye, right_eye), the right side a source joint name (BVH End
// Sites are named after their parent: Head_End). Every KP joint but the eyes
// must be given, each at most once.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/motion/joints.h"
#include "engine/motion/skeleton.h"

namespace kpe {

struct JointMap {
  std::string naming;                           // "cmu", "bandai-namco", ... or the map file
  std::array<std::string, kNumJoints> source;   // source joint name; empty: absent (eyes only)
};

// The built-in naming whose KP joints all exist among `joint_names`: CMU (both
// namings), Bandai-Namco, Mixamo, SMPL. Throws kpe::InputError naming `file`
// and the KP joints the closest naming misses when none fits.
JointMap joint_map_by_name(std::span<const std::string> joint_names, std::string_view file);

// Throws kpe::InputError with the line number for bad lines, unknown KP
// joints and repeats, and the list of missing KP joints.
JointMap parse_joint_map(std::string_view text, std::string_view file);
// The most a joint map file may hold: 1 MiB (one short line per KP joint).
inline constexpr uint64_t kMaxJointMapBytes = uint64_t{1} << 20;
// parse_joint_map of a file read within read_whole_file's bounds.
JointMap read_joint_map(const std::filesystem::path& path);

// The KP joints in KP order as source indices: the 17 KP joints when both
// eyes are mapped, else the 15 of skeleton kp15.
struct KpSelection {
  const Skeleton* skeleton;
  std::vector<int> source_index;
};

// Throws kpe::InputError naming `file` when a mapped joint is not among
// `joint_names`, or occurs more than once there.
KpSelection select_kp_joints(const JointMap& map, std::span<const std::string> joint_names,
                             std::string_view file);

// [frames, selection size, 3] from [frames, num_joints, 3].
std::vector<float> gather_kp_joints(const KpSelection& selection, const float* joints, int64_t frames,
                                    int num_joints);

}  // namespace kpe
