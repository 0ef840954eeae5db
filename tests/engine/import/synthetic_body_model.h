// The synthetic SMPL-family body model of the body model tests
// (test_body_model.cpp, test_smpl_sequences.cpp): six vertices, joints 0-4 a
// hand-written chain whose J_regressor rows average vertex pairs, every
// further joint (to reach SMPL's 24, SMPL+H's 52 or SMPL-X's 55) on vertex 5
// under joint 4, with its rest joints worked out by hand.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include "engine/import/body_model.h"
#include "engine/import/named_arrays.h"

namespace kpe_test::body_model {

using kpe::Array;
using kpe::BodyModel;
using kpe::BodyModelKind;
using kpe::NamedArrays;
using V3 = std::array<double, 3>;

inline constexpr double kPi = std::numbers::pi;
inline constexpr int kVertices = 6;
inline constexpr int kDirections = 2;
inline const std::string kModelFile = "model.npz";

// Rest joints (betas 0): J0 = (v0 + v1) / 2 = (0, 0, 1), J1 = (v1 + v2) / 2,
// ..., J4 = (v4 + v5) / 2; joints 5.. sit on v5.
inline const std::vector<V3> kVerts = {{0, 0, 0}, {0, 0, 2}, {0, 0, 2}, {2, 0, 2}, {0, 2, 2}, {2, 0, 4}};
inline const std::vector<V3> kRest = {{0, 0, 1}, {0, 0, 2}, {1, 0, 2}, {1, 1, 2}, {1, 1, 3}, {2, 0, 4}};
// After a 90-degree root rotation about z: J0 + Rz (Jk - J0).
inline const std::vector<V3> kRootRotated = {{0, 0, 1}, {0, 0, 2}, {0, 1, 2}, {-1, 1, 2}, {-1, 1, 3}, {0, 2, 4}};

inline NamedArrays synthetic_model(int joints, double root_parent = -1.0) {
  NamedArrays a;
  Array& vt = a["v_template"];
  vt.shape = {kVertices, 3};
  for (const V3& v : kVerts) vt.data.insert(vt.data.end(), v.begin(), v.end());
  // Direction 0 lifts v0 and v1 by 1 (J0 +1 z, J1 +0.5 z); direction 1
  // moves v5 by +2 x (J4 +1 x, joints 5.. +2 x).
  Array& sd = a["shapedirs"];
  sd.shape = {kVertices, 3, kDirections};
  sd.data.assign(kVertices * 3 * kDirections, 0.0);
  sd.data[(0 * 3 + 2) * kDirections + 0] = 1.0;
  sd.data[(1 * 3 + 2) * kDirections + 0] = 1.0;
  sd.data[(5 * 3 + 0) * kDirections + 1] = 2.0;
  Array& jr = a["J_regressor"];
  jr.shape = {joints, kVertices};
  jr.data.assign(static_cast<size_t>(joints) * kVertices, 0.0);
  for (int j = 0; j < joints; ++j) {
    if (j < 5) {
      jr.data[j * kVertices + j] = 0.5;
      jr.data[j * kVertices + j + 1] = 0.5;
    } else {
      jr.data[j * kVertices + 5] = 1.0;
    }
  }
  Array& kt = a["kintree_table"];
  kt.shape = {2, joints};
  kt.data.resize(2 * joints);
  for (int j = 0; j < joints; ++j) {
    kt.data[j] = j == 0 ? root_parent : std::min(j - 1, 4);
    kt.data[joints + j] = j;
  }
  return a;
}

inline void expect_mentions(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' in: " << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

}  // namespace kpe_test::body_model
