#include "engine/motion/motion_plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "engine/base/number_text.h"
#include "engine/motion/unit_guess.h"

namespace kpe {
namespace {

struct Point {
  double x, y, z;
};

// Coordinates are finite floats: their squares cannot overflow a double.
double distance(const Point& a, const Point& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// +x, -x, +y, -y, +z, -z: the direction `v` points most along, -1 for the
// zero vector. +z only when z is strictly the largest component, as the
// upright rule reads it.
int main_direction(const Point& v) {
  const double ax = std::fabs(v.x), ay = std::fabs(v.y), az = std::fabs(v.z);
  if (az > ax && az > ay) return v.z > 0 ? 4 : 5;
  if (ay > ax) return v.y > 0 ? 2 : 3;
  if (ax > 0) return v.x > 0 ? 0 : 1;
  return -1;
}

// Where no option of kpe's gives a body, the one that imports it anyway.
constexpr const char* kNoFix = " (--no-sanity imports it as it is)";

// Three significant digits: measures, not data ("157", "0.0157").
std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::string percent(double share) { return short_number(std::round(share * 100.0)) + "%"; }

std::string_view unit_words(std::string_view unit) {
  if (unit == "m") return "metres";
  if (unit == "cm") return "centimetres";
  if (unit == "mm") return "millimetres";
  if (unit == "in") return "inches";
  return "CMU units";
}

std::string height_problem(const BodyMeasures& m, const SourceFormat& read_as) {
  std::string problem = "standing height " + short_number(m.standing_height) + " m (a body is " +
                        short_number(kMinStandingHeight) + " to " + short_number(kMaxStandingHeight) + " m)";
  const UnitGuess guess = guess_units(m.standing_height / read_as.metres_per_unit);
  if (!(m.standing_height > 0) || guess.metres_per_unit == read_as.metres_per_unit)
    return problem + ": no unit makes it a body" + kNoFix;
  const std::string option = guess.unit == "cmu" ? "--scale " + number_text(guess.metres_per_unit)
                                                 : "--units " + std::string(guess.unit);
  return problem + ": " + std::string(unit_words(guess.unit)) + "? try " + option;
}

// The stored direction the trunk takes when the source's up axis is the
// one --up-axis would give instead of read_as.up, and that option.
struct OtherUpAxis {
  int direction;
  const char* option;
};
OtherUpAxis other_up_axis(UpAxis read_as) {
  // Read as y up, source z becomes stored -y; read as z up, source y is stored y.
  return read_as == UpAxis::y ? OtherUpAxis{3, "z"} : OtherUpAxis{2, "y"};
}

std::string upright_problem(const BodyMeasures& m, const SourceFormat& read_as) {
  std::string problem = "head above the pelvis in " + percent(m.upright_share()) + " of frames";
  const OtherUpAxis other = other_up_axis(read_as.up);
  if (m.trunk_along[other.direction] > 0.5)
    return problem + ", along the source's " + other.option + " axis in " +
           percent(m.trunk_along[other.direction]) + ": " + other.option + " up? try --up-axis " + other.option;
  if (m.trunk_along[5] > 0.5) return problem + ", below it in " + percent(m.trunk_along[5]) + ": upside down" + kNoFix;
  return problem + ": not a standing body along any axis" + kNoFix;
}

std::string speed_problem(const BodyMeasures& m, const SourceFormat& read_as) {
  return "joints faster than " + short_number(kMaxJointSpeed) + " m/s for " + short_number(m.fast_seconds) +
         " s (up to " + short_number(m.top_speed) + " m/s): not one body's motion, or not " +
         short_number(read_as.fps) + " fps? --fps sets the rate";
}

}  // namespace

double median_chain_height(const float* joints, int64_t frames, int num_joints,
                           const std::array<int, kNumJoints>& kp_index) {
  if (frames <= 0) return 0.0;
  const auto at = [&](int64_t frame, Joint j) {
    const float* p = joints + (frame * num_joints + kp_index[index(j)]) * 3;
    return Point{p[0], p[1], p[2]};
  };
  std::vector<double> heights(static_cast<size_t>(frames));
  for (int64_t f = 0; f < frames; ++f) {
    const Point pelvis = at(f, Joint::pelvis);
    const auto leg = [&](Joint hip, Joint knee, Joint foot) {
      return distance(pelvis, at(f, hip)) + distance(at(f, hip), at(f, knee)) + distance(at(f, knee), at(f, foot));
    };
    heights[f] = distance(at(f, Joint::head), at(f, Joint::neck)) + distance(at(f, Joint::neck), pelvis) +
                 0.5 * (leg(Joint::left_hip, Joint::left_knee, Joint::left_foot) +
                        leg(Joint::right_hip, Joint::right_knee, Joint::right_foot));
  }
  const auto middle = heights.begin() + frames / 2;
  std::nth_element(heights.begin(), middle, heights.end());
  return *middle;
}

BodyMeasures measure_body(const Skeleton& skeleton, const float* joints, int64_t frames, int num_joints,
                          double fps) {
  BodyMeasures m;
  m.frames = frames;
  if (frames <= 0) return m;
  // Only the eyes may be absent from a skeleton (skeleton.h): every joint
  // read here but in the speed loop, which skips absent ones, is there.
  const auto point = [&](int64_t frame, int kp_joint) {
    const float* p = joints + (frame * num_joints + skeleton.kp_index[kp_joint]) * 3;
    return Point{p[0], p[1], p[2]};
  };
  const auto at = [&](int64_t frame, Joint j) { return point(frame, index(j)); };
  std::array<int64_t, 6> along{};
  for (int64_t f = 0; f < frames; ++f) {
    const Point pelvis = at(f, Joint::pelvis), head = at(f, Joint::head);
    const int direction = main_direction({head.x - pelvis.x, head.y - pelvis.y, head.z - pelvis.z});
    if (direction >= 0) ++along[direction];
  }
  for (int d = 0; d < 6; ++d) m.trunk_along[d] = static_cast<double>(along[d]) / static_cast<double>(frames);
  m.standing_height = median_chain_height(joints, frames, num_joints, skeleton.kp_index);

  // Steps of at least 1/30 s: at 120 fps a frame-to-frame step would read
  // a millimetre of capture noise as speed.
  const int64_t step = std::max<int64_t>(1, std::llround(fps / kKpFps));
  int64_t fast = 0;
  for (int64_t f = 0; f + step < frames; ++f) {
    double fastest = 0;
    for (int j = 0; j < kNumJoints; ++j)
      if (skeleton.kp_index[j] >= 0) fastest = std::max(fastest, distance(point(f, j), point(f + step, j)));
    fastest *= fps / static_cast<double>(step);
    m.top_speed = std::max(m.top_speed, fastest);
    fast += fastest > kMaxJointSpeed;
  }
  m.fast_seconds = static_cast<double>(fast) / fps;
  return m;
}

std::optional<std::string> implausibility(const BodyMeasures& measures, const SourceFormat& read_as) {
  if (!(measures.standing_height >= kMinStandingHeight && measures.standing_height <= kMaxStandingHeight))
    return height_problem(measures, read_as);
  if (!(measures.upright_share() > 0.5)) return upright_problem(measures, read_as);
  if (measures.fast_seconds > kMaxFastSeconds) return speed_problem(measures, read_as);
  return std::nullopt;
}

}  // namespace kpe
