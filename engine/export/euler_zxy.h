// Rotation matrices as BVH's "Zrotation Xrotation Yrotation" angles
// (R = Rz(a) Rx(b) Ry(c), column vectors, the order engine/import/bvh_fk.h
// composes), kept continuous from frame to frame: of the two angle triples
// that give R, the one nearest the previous frame's, each angle moved by
// whole turns to lie within half a turn of it, so that a DCC tool
// interpolating keys does not spin a joint through 360 degrees.
#pragma once

#include <array>

#include <Eigen/Core>

namespace kpe {

using EulerZxy = std::array<double, 3>;  // degrees: Z, X, Y

EulerZxy euler_zxy(const Eigen::Matrix3d& r);
EulerZxy euler_zxy_near(const Eigen::Matrix3d& r, const EulerZxy& previous);

}  // namespace kpe
