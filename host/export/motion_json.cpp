#include "host/export/motion_json.h"

#include <charconv>

#include <nlohmann/json.hpp>

namespace kpe {
namespace {

void append_float(std::string& out, float value) {
  char buffer[32];
  out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

}  // namespace

std::string motion_json(const MotionJsonHeader& header, const KinematicTree& tree, const float* joints,
                        int64_t frames) {
  nlohmann::ordered_json head;
  head["name"] = header.name;
  head["skeleton"] = tree.skeleton;
  head["fps"] = header.fps;
  head["units"] = header.units;
  head["up_axis"] = header.up_axis;
  head["joints"] = tree.names;
  head["parents"] = tree.parents;
  std::string out = head.dump();
  out.pop_back();  // the closing brace: the frames follow
  out += ", \"frames\": [";
  const int J = tree.size();
  for (int64_t t = 0; t < frames; ++t) {
    out += t ? ",\n[" : "\n[";
    for (int j = 0; j < J; ++j) {
      out += j ? ", [" : "[";
      for (int k = 0; k < 3; ++k) {
        if (k) out += ", ";
        append_float(out, joints[(t * J + j) * 3 + k]);
      }
      out += ']';
    }
    out += ']';
  }
  out += "]}\n";
  return out;
}

}  // namespace kpe
