#include "engine/import/bvh_fk.h"

#include <algorithm>
#include <array>
#include <span>
#include <utility>

namespace kpe {
namespace {

// Frames per block: every per-joint step runs over a block of frames held
// structure-of-arrays, so the compiler vectorises it across frames.
constexpr int kBlock = 64;

struct JointStep {
  int parent;                  // slot of the parent's world transform
  int slot;                    // slot this joint's world transform goes to
  int output;                  // its index in an output frame, -1: not output
  std::array<float, 3> offset;
  std::array<int, 3> position_column;  // -1: translate by the offset
  std::array<int, 3> rotation_column;  // in composition order
  std::array<int, 3> rotation_axis;    // 0 x, 1 y, 2 z
  bool rotates;                        // false for End Sites
};

// The steps that place `wanted` and their ancestors, in file order (parents
// first), and nothing else: a file of 300,000 End Sites costs the few
// joints kept. A joint's world transform lives in a slot from its step to
// its last needed child's (or, for a leaf, its own output), and slots are
// reused: a chain 40,000 joints deep needs two. The last slot holds the
// identity that roots hang from.
struct Plan {
  std::vector<JointStep> steps;
  int slots = 0;
  std::vector<std::pair<size_t, int>> repeats;  // (output index, the earlier output of the same joint)
};

Plan plan_of(const BvhMotion& motion, std::span<const int> wanted) {
  const int joints = static_cast<int>(motion.joints.size());
  constexpr int kNotNeeded = -2, kNoChild = -1;
  std::vector<int> last_child(joints, kNotNeeded);  // kNotNeeded, kNoChild or the last needed child
  for (const int w : wanted)
    for (int j = w; j >= 0 && last_child[j] == kNotNeeded; j = motion.joints[j].parent) last_child[j] = kNoChild;
  for (int j = 0; j < joints; ++j)
    if (last_child[j] != kNotNeeded && motion.joints[j].parent >= 0) last_child[motion.joints[j].parent] = j;
  Plan plan;
  std::vector<int> output(joints, -1);
  for (size_t k = 0; k < wanted.size(); ++k) {
    if (output[wanted[k]] >= 0)
      plan.repeats.emplace_back(k, output[wanted[k]]);  // a joint map may give one joint twice
    else
      output[wanted[k]] = static_cast<int>(k);
  }

  std::vector<int> slot_of(joints, -1), free_slots;
  const int origin = -1;  // replaced by the identity's slot once the count is known
  for (int j = 0; j < joints; ++j) {
    if (last_child[j] == kNotNeeded) continue;
    const BvhJoint& bj = motion.joints[j];
    int slot;
    if (free_slots.empty()) {
      slot = plan.slots++;
    } else {
      slot = free_slots.back();
      free_slots.pop_back();
    }
    slot_of[j] = slot;
    JointStep s{bj.parent < 0 ? origin : slot_of[bj.parent], slot, output[j], bj.offset, {-1, -1, -1}, {}, {},
                !bj.end_site};
    int r = 0;
    for (size_t k = 0; k < bj.channels.size(); ++k) {
      const int c = static_cast<int>(bj.channels[k]);
      const int column = bj.first_column + static_cast<int>(k);
      if (c < 3) {
        s.position_column[c] = column;
      } else {
        s.rotation_column[r] = column;
        s.rotation_axis[r++] = c - 3;
      }
    }
    plan.steps.push_back(s);
    // Freed after this step: the parent once its last needed child is
    // placed, this joint when nothing hangs from it.
    if (bj.parent >= 0 && last_child[bj.parent] == j) free_slots.push_back(slot_of[bj.parent]);
    if (last_child[j] == kNoChild) free_slots.push_back(slot);
  }
  for (JointStep& s : plan.steps)
    if (s.parent == origin) s.parent = plan.slots;
  ++plan.slots;
  return plan;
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

void bvh_joint_positions(const BvhMotion& motion, std::span<const int> wanted, int64_t first, int64_t count,
                         float* out) {
  const Plan plan = plan_of(motion, wanted);
  const size_t width = wanted.size();
  const int columns = motion.columns;
  std::vector<BlockTransform> world(plan.slots);
  BlockTransform& origin = world.back();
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
    for (const JointStep& step : plan.steps) {
      BlockTransform& placed = world[step.slot];
      place(step, channels, world[step.parent], placed);
      if (step.output < 0) continue;  // copied out now: the slot may be reused by the next step
      for (int b = 0; b < n; ++b) {
        float* at = out + ((t0 + b) * width + step.output) * 3;
        for (int r = 0; r < 3; ++r) at[r] = placed.position[r][b];
      }
    }
    for (const auto& [k, earlier] : plan.repeats)
      for (int b = 0; b < n; ++b) {
        float* frame = out + (t0 + b) * width * 3;
        std::copy_n(frame + 3 * earlier, 3, frame + 3 * k);
      }
  }
}

std::vector<float> bvh_joint_positions(const BvhMotion& motion, std::span<const int> wanted) {
  std::vector<float> out(static_cast<size_t>(motion.frames) * wanted.size() * 3);
  bvh_joint_positions(motion, wanted, 0, motion.frames, out.data());
  return out;
}

namespace {

std::vector<int> every_joint(const BvhMotion& motion) {
  std::vector<int> all(motion.joints.size());
  for (size_t j = 0; j < all.size(); ++j) all[j] = static_cast<int>(j);
  return all;
}

}  // namespace

void bvh_world_positions(const BvhMotion& motion, int64_t first, int64_t count, float* out) {
  bvh_joint_positions(motion, every_joint(motion), first, count, out);
}

std::vector<float> bvh_world_positions(const BvhMotion& motion) {
  return bvh_joint_positions(motion, every_joint(motion));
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
