#include "engine/import/bvh_fk.h"

#include <algorithm>
#include <array>

namespace kpe {
namespace {

// Frames per block: every per-joint step runs over a block of frames held
// structure-of-arrays, so the compiler vectorises it across frames.
constexpr int kBlock = 64;

struct JointStep {
  int parent;                  // slot of the parent's world transform
  std::array<float, 3> offset;
  std::array<int, 3> position_column;  // -1: translate by the offset
  std::array<int, 3> rotation_column;  // in composition order
  std::array<int, 3> rotation_axis;    // 0 x, 1 y, 2 z
  bool rotates;                        // false for End Sites
};

std::vector<JointStep> plan_of(const BvhMotion& motion) {
  const int joints = static_cast<int>(motion.joints.size());
  std::vector<JointStep> steps;
  for (const BvhJoint& j : motion.joints) {
    JointStep s{j.parent < 0 ? joints : j.parent, j.offset, {-1, -1, -1}, {}, {}, !j.end_site};
    int r = 0;
    for (size_t k = 0; k < j.channels.size(); ++k) {
      const int c = static_cast<int>(j.channels[k]);
      const int column = j.first_column + static_cast<int>(k);
      if (c < 3) {
        s.position_column[c] = column;
      } else {
        s.rotation_column[r] = column;
        s.rotation_axis[r++] = c - 3;
      }
    }
    steps.push_back(s);
  }
  return steps;
}

// sin and cos of angles in degrees, branch-free so that it vectorises:
// reduction by quarter turns (exact in degrees), then the Cephes float
// minimax polynomials on [-45, 45] degrees (error below 1e-7).
void sincos_degrees(const float* degrees, float* sin_out, float* cos_out) {
  constexpr float kRound = 12582912.0f;  // 1.5 * 2^23: adding it rounds to an integer
  constexpr float kRadiansPerDegree = 0.017453292519943295f;
  for (int b = 0; b < kBlock; ++b) {
    const float quarters = (degrees[b] * (1.0f / 90.0f) + kRound) - kRound;
    const int q = static_cast<int>(quarters);
    const float x = (degrees[b] - quarters * 90.0f) * kRadiansPerDegree;
    const float z = x * x;
    const float s = x + x * z * ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f);
    const float c = 1.0f - 0.5f * z + z * z * ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f);
    const bool swap = (q & 1) != 0;
    const float sin_abs = swap ? c : s;
    const float cos_abs = swap ? s : c;
    sin_out[b] = (q & 2) ? -sin_abs : sin_abs;
    cos_out[b] = ((q + 1) & 2) ? -cos_abs : cos_abs;
  }
}

// World transforms of one block: rotation [9][kBlock] row-major, position [3][kBlock].
struct BlockTransform {
  float rotation[9][kBlock];
  float position[3][kBlock];
};

// m = m * R(axis, angle): only the two columns other than `axis` change.
void rotate_columns(BlockTransform& m, int axis, const float* s, const float* c) {
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  for (int r = 0; r < 3; ++r) {
    float* __restrict mi = m.rotation[3 * r + i];
    float* __restrict mj = m.rotation[3 * r + j];
    for (int b = 0; b < kBlock; ++b) {
      const float a = mi[b], d = mj[b];
      mi[b] = c[b] * a + s[b] * d;
      mj[b] = c[b] * d - s[b] * a;
    }
  }
}

void place(const JointStep& step, const float (*channels)[kBlock], const BlockTransform& parent,
           BlockTransform& world) {
  float translation[3][kBlock];
  for (int k = 0; k < 3; ++k) {
    if (step.position_column[k] >= 0)
      std::copy_n(channels[step.position_column[k]], kBlock, translation[k]);
    else
      std::fill_n(translation[k], kBlock, step.offset[k]);
  }
  for (int r = 0; r < 3; ++r)
    for (int b = 0; b < kBlock; ++b)
      world.position[r][b] = parent.position[r][b] + parent.rotation[3 * r][b] * translation[0][b] +
                             parent.rotation[3 * r + 1][b] * translation[1][b] +
                             parent.rotation[3 * r + 2][b] * translation[2][b];
  if (!step.rotates) return;
  std::copy_n(&parent.rotation[0][0], 9 * kBlock, &world.rotation[0][0]);
  for (int k = 0; k < 3; ++k) {
    float s[kBlock], c[kBlock];
    sincos_degrees(channels[step.rotation_column[k]], s, c);
    rotate_columns(world, step.rotation_axis[k], s, c);
  }
}

}  // namespace

void bvh_world_positions(const BvhMotion& motion, int64_t first, int64_t count, float* out) {
  const std::vector<JointStep> steps = plan_of(motion);
  const int joints = static_cast<int>(steps.size());
  const int columns = motion.columns;
  // One slot per joint, plus the identity that roots hang from.
  std::vector<BlockTransform> world(joints + 1);
  BlockTransform& origin = world[joints];
  for (int e = 0; e < 9; ++e) std::fill_n(origin.rotation[e], kBlock, e % 4 == 0 ? 1.0f : 0.0f);
  for (auto& p : origin.position) std::fill_n(p, kBlock, 0.0f);
  std::vector<float> channel_storage(static_cast<size_t>(std::max(columns, 1)) * kBlock, 0.0f);
  auto* channels = reinterpret_cast<float(*)[kBlock]>(channel_storage.data());

  for (int64_t t0 = 0; t0 < count; t0 += kBlock) {
    const int n = static_cast<int>(std::min<int64_t>(kBlock, count - t0));
    for (int b = 0; b < n; ++b) {
      const float* row = motion.frame(first + t0 + b);
      for (int c = 0; c < columns; ++c) channels[c][b] = row[c];
    }
    for (int j = 0; j < joints; ++j) place(steps[j], channels, world[steps[j].parent], world[j]);
    for (int b = 0; b < n; ++b) {
      float* frame = out + (t0 + b) * joints * 3;
      for (int j = 0; j < joints; ++j)
        for (int r = 0; r < 3; ++r) frame[3 * j + r] = world[j].position[r][b];
    }
  }
}

std::vector<float> bvh_world_positions(const BvhMotion& motion) {
  std::vector<float> out(static_cast<size_t>(motion.frames) * motion.joints.size() * 3);
  bvh_world_positions(motion, 0, motion.frames, out.data());
  return out;
}

std::vector<float> bvh_rest_positions(const BvhMotion& motion) {
  std::vector<float> out(motion.joints.size() * 3);
  for (size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    for (int k = 0; k < 3; ++k)
      out[3 * j + k] = joint.offset[k] + (joint.parent < 0 ? 0.0f : out[3 * joint.parent + k]);
  }
  return out;
}

}  // namespace kpe
