#include "engine/export/euler_zxy.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kpe {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

double near_turn(double angle, double previous) {
  return angle + 360.0 * std::round((previous - angle) / 360.0);
}

EulerZxy unwrapped(EulerZxy e, const EulerZxy& previous) {
  for (int k = 0; k < 3; ++k) e[k] = near_turn(e[k], previous[k]);
  return e;
}

double distance(const EulerZxy& a, const EulerZxy& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

}  // namespace

// R = Rz Rx Ry has R(2,1) = sin b, R(0,1) = -sin a cos b, R(1,1) = cos a cos b,
// R(2,0) = -cos b sin c, R(2,2) = cos b cos c.
EulerZxy euler_zxy(const Eigen::Matrix3d& r) {
  const double b = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  if (std::cos(b) < 1e-9) {  // gimbal lock: only a + c (or a - c) is defined; c = 0
    return {std::atan2(r(1, 0), r(0, 0)) * kDegrees, b * kDegrees, 0.0};
  }
  return {std::atan2(-r(0, 1), r(1, 1)) * kDegrees, b * kDegrees, std::atan2(-r(2, 0), r(2, 2)) * kDegrees};
}

EulerZxy euler_zxy_near(const Eigen::Matrix3d& r, const EulerZxy& previous) {
  const EulerZxy e = euler_zxy(r);
  // (a + 180, 180 - b, c + 180) gives the same rotation.
  const EulerZxy other = unwrapped({e[0] + 180.0, 180.0 - e[1], e[2] + 180.0}, previous);
  const EulerZxy first = unwrapped(e, previous);
  return distance(other, previous) < distance(first, previous) ? other : first;
}

}  // namespace kpe
