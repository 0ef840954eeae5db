#include "engine/import/joint_map.h"

#include <algorithm>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/io/whole_file.h"

namespace kpe {
namespace {

constexpr int kBodyJoints = kNumJoints - 2;  // all but the eyes

// A built-in naming: the source name of each KP joint but the eyes, in KP
// order, and the eye names when the skeleton has them.
struct Naming {
  std::string_view name;
  std::array<std::string_view, kBodyJoints> body;
  std::array<std::string_view, 2> eyes;  // empty: the naming has none
};

// KP order: pelvis, left/right hip, knee, foot, neck, left/right shoulder,
// head, left/right elbow, wrist. The KP foot is the toe/ball joint, the KP
// shoulder the gleno-humeral joint (not the collar), the KP neck the upper
// neck joint, the KP pelvis the hips joint that carries the translation.
constexpr Naming kNamings[] = {
    // CMU, ASF-style names (01_01): LeftShoulder is the collar, Neck1 the upper neck.
    {"cmu",
     {"Hips", "LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg", "LeftToeBase", "RightToeBase", "Neck1",
      "LeftArm", "RightArm", "Head", "LeftForeArm", "RightForeArm", "LeftHand", "RightHand"},
     {}},
    // CMU, anatomical names (131_*): the collar is LeftCollar, lowerneck below Neck.
    {"cmu-anatomical",
     {"Hips", "LeftHip", "RightHip", "LeftKnee", "RightKnee", "LeftToe", "RightToe", "Neck",
      "LeftShoulder", "RightShoulder", "Head", "LeftElbow", "RightElbow", "LeftWrist", "RightWrist"},
     {}},
    // Bandai-Namco-Research-Motiondataset: Hips under a static joint_Root.
    {"bandai-namco",
     {"Hips", "UpperLeg_L", "UpperLeg_R", "LowerLeg_L", "LowerLeg_R", "Toes_L", "Toes_R", "Neck",
      "UpperArm_L", "UpperArm_R", "Head", "LowerArm_L", "LowerArm_R", "Hand_L", "Hand_R"},
     {}},
    {"mixamo",
     {"mixamorig:Hips", "mixamorig:LeftUpLeg", "mixamorig:RightUpLeg", "mixamorig:LeftLeg",
      "mixamorig:RightLeg", "mixamorig:LeftToeBase", "mixamorig:RightToeBase", "mixamorig:Neck",
      "mixamorig:LeftArm", "mixamorig:RightArm", "mixamorig:Head", "mixamorig:LeftForeArm",
      "mixamorig:RightForeArm", "mixamorig:LeftHand", "mixamorig:RightHand"},
     {"mixamorig:LeftEye", "mixamorig:RightEye"}},
    {"smpl",
     {"pelvis", "left_hip", "right_hip", "left_knee", "right_knee", "left_foot", "right_foot", "neck",
      "left_shoulder", "right_shoulder", "head", "left_elbow", "right_elbow", "left_wrist", "right_wrist"},
     {"left_eye", "right_eye"}},
    // SMPL-X names its eyes after the hand-face model.
    {"smplx",
     {"pelvis", "left_hip", "right_hip", "left_knee", "right_knee", "left_foot", "right_foot", "neck",
      "left_shoulder", "right_shoulder", "head", "left_elbow", "right_elbow", "left_wrist", "right_wrist"},
     {"left_eye_smplhf", "right_eye_smplhf"}},
};

bool is_eye(int kp) { return kp == index(Joint::left_eye) || kp == index(Joint::right_eye); }

std::string joint_list(const std::vector<int>& kp_joints) {
  std::string list;
  for (int j : kp_joints) list += (list.empty() ? "" : ", ") + std::string(joint_id(static_cast<Joint>(j)));
  return list;
}

bool contains(std::span<const std::string> names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string_view trimmed(std::string_view s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

int kp_joint_from_id(std::string_view id) {
  for (int j = 0; j < kNumJoints; ++j)
    if (joint_id(static_cast<Joint>(j)) == id) return j;
  return -1;
}

}  // namespace

JointMap joint_map_by_name(std::span<const std::string> joint_names, std::string_view file) {
  const Naming* closest = nullptr;
  std::vector<int> closest_missing;
  for (const Naming& naming : kNamings) {
    std::vector<int> missing;
    for (int j = 0; j < kBodyJoints; ++j)
      if (!contains(joint_names, naming.body[j])) missing.push_back(j);
    if (missing.empty()) {
      JointMap map{std::string(naming.name), {}};
      for (int j = 0; j < kBodyJoints; ++j) map.source[j] = naming.body[j];
      if (!naming.eyes[0].empty() && contains(joint_names, naming.eyes[0]) &&
          contains(joint_names, naming.eyes[1])) {
        map.source[index(Joint::left_eye)] = naming.eyes[0];
        map.source[index(Joint::right_eye)] = naming.eyes[1];
      }
      return map;
    }
    if (closest == nullptr || missing.size() < closest_missing.size()) {
      closest = &naming;
      closest_missing = std::move(missing);
    }
  }
  throw InputError(std::string(file) + ": skeleton fits no built-in joint naming (closest: " +
                   std::string(closest->name) + ", missing KP joints " + joint_list(closest_missing) +
                   "); give a joint map file");
}

JointMap parse_joint_map(std::string_view text, std::string_view file) {
  JointMap map{std::string(file), {}};
  std::array<int, kNumJoints> given_on{};  // line of each assignment, 0: not given
  int line_number = 0;
  for (size_t start = 0; start < text.size();) {
    const size_t end = std::min(text.find('\n', start), text.size());
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const std::string at = std::string(file) + ":" + std::to_string(line_number) + ": ";
    line = trimmed(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    if (eq == std::string_view::npos)
      throw InputError(at + "expected 'kp_joint = source_joint', found " + shown_text(line));
    const std::string_view kp_id = trimmed(line.substr(0, eq));
    const std::string_view source = trimmed(line.substr(eq + 1));
    const int kp = kp_joint_from_id(kp_id);
    if (kp < 0) {
      std::vector<int> all(kNumJoints);
      for (int j = 0; j < kNumJoints; ++j) all[j] = j;
      throw InputError(at + "unknown KP joint " + shown_text(kp_id) + " (known: " + joint_list(all) + ")");
    }
    if (source.empty()) throw InputError(at + std::string(kp_id) + " has no source joint");
    if (given_on[kp] != 0)
      throw InputError(at + std::string(kp_id) + " given again (first on line " + std::to_string(given_on[kp]) + ")");
    given_on[kp] = line_number;
    map.source[kp] = source;
  }
  std::vector<int> missing;
  for (int j = 0; j < kNumJoints; ++j)
    if (!is_eye(j) && map.source[j].empty()) missing.push_back(j);
  if (!missing.empty()) throw InputError(std::string(file) + ": joint map misses KP joints " + joint_list(missing));
  return map;
}

JointMap read_joint_map(const std::filesystem::path& path) {
  return parse_joint_map(read_whole_file(path.string(), "joint map", kMaxJointMapBytes), path.string());
}

KpSelection select_kp_joints(const JointMap& map, std::span<const std::string> joint_names,
                             std::string_view file) {
  const bool left_eye = !map.source[index(Joint::left_eye)].empty();
  const bool right_eye = !map.source[index(Joint::right_eye)].empty();
  if (left_eye != right_eye)
    throw InputError(std::string(file) + ": joint map " + map.naming + " gives one eye only (give both or neither)");
  KpSelection selection{&skeleton_by_name(left_eye ? "kp17" : "kp15"), {}};
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string& name = map.source[j];
    if (name.empty()) continue;
    const auto count = std::count(joint_names.begin(), joint_names.end(), name);
    const std::string item = "joint " + shown_text(name) + " (KP " + std::string(joint_id(static_cast<Joint>(j))) +
                             " in joint map " + map.naming + ")";
    if (count == 0) throw InputError(std::string(file) + ": " + item + " is not in the skeleton");
    if (count > 1)
      throw InputError(std::string(file) + ": " + item + " occurs " + std::to_string(count) + " times in the skeleton");
    selection.source_index.push_back(
        static_cast<int>(std::find(joint_names.begin(), joint_names.end(), name) - joint_names.begin()));
  }
  return selection;
}

std::vector<float> gather_kp_joints(const KpSelection& selection, const float* joints, int64_t frames,
                                    int num_joints) {
  const size_t width = selection.source_index.size();
  std::vector<float> out(static_cast<size_t>(frames) * width * 3);
  for (int64_t t = 0; t < frames; ++t) {
    const float* in = joints + t * num_joints * 3;
    float* row = out.data() + t * width * 3;
    for (size_t k = 0; k < width; ++k) std::copy_n(in + 3 * selection.source_index[k], 3, row + 3 * k);
  }
  return out;
}

}  // namespace kpe
