#include "engine/export/bvh_writer.h"

#include <charconv>
#include <cstdio>
#include <functional>
#include <vector>

namespace kpe {
namespace {

void append_number(std::string& out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

const char* channel_name(BvhChannel c) {
  switch (c) {
    case BvhChannel::x_position: return "Xposition";
    case BvhChannel::y_position: return "Yposition";
    case BvhChannel::z_position: return "Zposition";
    case BvhChannel::x_rotation: return "Xrotation";
    case BvhChannel::y_rotation: return "Yrotation";
    case BvhChannel::z_rotation: return "Zrotation";
  }
  return "";
}

}  // namespace

std::string bvh_text(const BvhMotion& motion) {
  std::vector<std::vector<int>> children(motion.joints.size());
  for (size_t j = 0; j < motion.joints.size(); ++j)
    if (motion.joints[j].parent >= 0) children[motion.joints[j].parent].push_back(static_cast<int>(j));
  std::string out = "HIERARCHY\n";
  const std::function<void(int, int)> write = [&](int j, int depth) {
    const BvhJoint& joint = motion.joints[j];
    const std::string indent(2 * depth, ' ');
    out += indent + (joint.end_site ? "End Site" : (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name) + "\n";
    out += indent + "{\n" + indent + "  OFFSET";
    for (float v : joint.offset) append_number(out += ' ', v);
    out += '\n';
    if (!joint.end_site) {
      out += indent + "  CHANNELS " + std::to_string(joint.channels.size());
      for (BvhChannel c : joint.channels) out += std::string(" ") + channel_name(c);
      out += '\n';
    }
    for (int child : children[j]) write(child, depth + 1);
    out += indent + "}\n";
  };
  for (size_t j = 0; j < motion.joints.size(); ++j)
    if (motion.joints[j].parent < 0) write(static_cast<int>(j), 0);
  char header[96];
  std::snprintf(header, sizeof header, "MOTION\nFrames: %lld\nFrame Time: %.9g\n",
                static_cast<long long>(motion.frames), motion.frame_time);
  out += header;
  for (int64_t t = 0; t < motion.frames; ++t) {
    const float* row = motion.frame(t);
    for (int c = 0; c < motion.columns; ++c) {
      if (c) out += ' ';
      append_number(out, row[c]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace kpe
