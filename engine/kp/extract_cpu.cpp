#include "engine/kp/extract_cpu.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <cmath>

#include "engine/base/error.h"
#include "engine/kp/phrase_plan.h"
#include "engine/kp/release_float32.h"

namespace kpe {
namespace {

// Frames are evaluated in blocks, structure-of-arrays: each per-frame
// quantity is a row of kSpan doubles (the block's frames plus the frame
// before and after), so every loop below runs over consecutive frames and
// the compiler vectorises it.
constexpr int kBlock = 16;
constexpr int kSpan = kBlock + 2;
// Frames per work item, the unit the pool hands out.
constexpr int64_t kFramesPerItem = 2048;
constexpr int kCoords = kNumJoints * 3;

using Row = double[kSpan];

// Per-frame quantities of the state frames s0 .. s0+n-1 of a block.
struct BlockState {
  explicit BlockState(const PhrasePlan& plan) : pdp(plan.pdp.size()), lap(plan.lap.size()) {}
  Row x[kCoords];        // joint j coordinate c at [3j + c]
  Row axis[3][3];        // right, forward, up; [axis][coordinate]
  Row projected[kCoords];  // (x_j - pelvis) on axis a at [3j + a]
  std::vector<std::array<double, kSpan>> pdp, lap;  // per plan entry
};

// The values of one block's output frames, column by column.
struct BlockValues {
  double v[kNumPhrases][kBlock] = {};  // unavailable columns stay 0
};

// The official profile's pair projection of joints a and b (coordinate
// offsets) at state frame t, in the release's float32 (release_float32.h):
// s.x holds the float32 input exactly.
double release_pair_projection(const BlockState& s, int a, int b, int t) {
  auto d = [&](int c) { return static_cast<float>(s.x[a + c][t]) - static_cast<float>(s.x[b + c][t]); };
  return release::diagonal_projection(d(0), d(1), d(2));
}

// The official profile's limb angle of the state frames 0 .. n-1, likewise.
void release_limb_angles(const BlockState& s, const LimbVectors& limb, int n, double* out) {
  const int h1 = 3 * index(limb.v1_head), t1 = 3 * index(limb.v1_tail);
  const int h2 = 3 * index(limb.v2_head), t2 = 3 * index(limb.v2_tail);
  for (int t = 0; t < n; ++t) {
    float v[3], a[3];
    for (int c = 0; c < 3; ++c) {
      v[c] = static_cast<float>(s.x[h1 + c][t]) - static_cast<float>(s.x[t1 + c][t]);
      a[c] = static_cast<float>(s.x[h2 + c][t]) - static_cast<float>(s.x[t2 + c][t]);
    }
    out[t] = release::limb_angle(v, a);
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// Built for AVX2 as well as baseline x86-64; the loader picks what the CPU has.
#define KPE_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define KPE_VECTOR_CLONES
#endif

KPE_VECTOR_CLONES
void evaluate_state(const float* joints, int n, const PhrasePlan& plan,
                    const std::vector<LimbVectors>& limbs, Profile profile, BlockState& s) {
  for (int t = 0; t < n; ++t)
    for (int c = 0; c < kCoords; ++c) s.x[c][t] = joints[t * kCoords + c];
  const int lhip = 3 * index(Joint::left_hip), rhip = 3 * index(Joint::right_hip);
  for (int t = 0; t < n; ++t) {
    // right = normalize(rhip - lhip), forward = normalize(up x right); a zero
    // vector stays zero (a degenerate pose gives class 0, not NaN).
    const double rx = s.x[rhip][t] - s.x[lhip][t], ry = s.x[rhip + 1][t] - s.x[lhip + 1][t],
                 rz = s.x[rhip + 2][t] - s.x[lhip + 2][t];
    const double rn = std::sqrt(rx * rx + ry * ry + rz * rz), ri = rn > 0 ? 1 / rn : 0;
    s.axis[0][0][t] = rx * ri, s.axis[0][1][t] = ry * ri, s.axis[0][2][t] = rz * ri;
    const double fx = -s.axis[0][1][t], fy = s.axis[0][0][t];
    const double fn = std::sqrt(fx * fx + fy * fy), fi = fn > 0 ? 1 / fn : 0;
    s.axis[1][0][t] = fx * fi, s.axis[1][1][t] = fy * fi, s.axis[1][2][t] = 0;
    s.axis[2][0][t] = 0, s.axis[2][1][t] = 0, s.axis[2][2][t] = 1;
  }
  const int pelvis = 3 * index(Joint::pelvis);
  for (int j = 0; j < kNumJoints; ++j)
    for (int t = 0; t < n; ++t) {
      const double qx = s.x[3 * j][t] - s.x[pelvis][t], qy = s.x[3 * j + 1][t] - s.x[pelvis + 1][t],
                   qz = s.x[3 * j + 2][t] - s.x[pelvis + 2][t];
      for (int a = 0; a < 3; ++a)
        s.projected[3 * j + a][t] = qx * s.axis[a][0][t] + qy * s.axis[a][1][t] + qz * s.axis[a][2][t];
    }
  for (size_t e = 0; e < plan.pdp.size(); ++e) {
    const int a = 3 * plan.pdp[e].a, b = 3 * plan.pdp[e].b;
    for (int t = 0; t < n; ++t) {
      const double dx = s.x[a][t] - s.x[b][t], dy = s.x[a + 1][t] - s.x[b + 1][t], dz = s.x[a + 2][t] - s.x[b + 2][t];
      s.pdp[e][t] = profile == Profile::paper ? std::sqrt(dx * dx + dy * dy + dz * dz) : release_pair_projection(s, a, b, t);
    }
  }
  for (size_t e = 0; e < limbs.size(); ++e) {
    if (profile == Profile::official) {
      release_limb_angles(s, limbs[e], n, s.lap[e].data());
      continue;
    }
    const int h1 = 3 * index(limbs[e].v1_head), t1 = 3 * index(limbs[e].v1_tail);
    const int h2 = 3 * index(limbs[e].v2_head), t2 = 3 * index(limbs[e].v2_tail);
    double sine[kSpan], cosine[kSpan];  // |v1 x v2| and v1 . v2, in a loop that vectorises
    for (int t = 0; t < n; ++t) {
      double v1[3], v2[3];
      for (int c = 0; c < 3; ++c) v1[c] = s.x[h1 + c][t] - s.x[t1 + c][t], v2[c] = s.x[h2 + c][t] - s.x[t2 + c][t];
      const double cx = v1[1] * v2[2] - v1[2] * v2[1], cy = v1[2] * v2[0] - v1[0] * v2[2],
                   cz = v1[0] * v2[1] - v1[1] * v2[0];
      sine[t] = std::sqrt(cx * cx + cy * cy + cz * cz);
      cosine[t] = v1[0] * v2[0] + v1[1] * v2[1] + v1[2] * v2[2];
    }
    // atan2(|v1 x v2|, v1 . v2) keeps full precision near 0 and pi, where an
    // arccos of the cosine does not.
    for (int t = 0; t < n; ++t) s.lap[e][t] = std::atan2(sine[t], cosine[t]);
  }
}

// Output frames f0 .. f0+m-1 of a sequence [begin, end); state frame t is
// frame s0 + t. Differenced and velocity columns are written for every
// frame by the general rule first, then the first and last frames of the
// sequence copy their neighbour.
struct BlockFrames {
  int64_t f0, m, s0, begin, end;
};

KPE_VECTOR_CLONES
void evaluate_columns(const BlockFrames& b, const PhrasePlan& plan, const BlockState& s, BlockValues& out) {
  const int o = static_cast<int>(b.f0 - b.s0);  // state index of output frame 0
  const int m = static_cast<int>(b.m);
  // A block that starts its sequence (o == 0) has no frame before its first
  // output frame: that frame is patched below.
  const int shift = o == 0 ? 1 : 0;
  auto differenced = [&](int column, const double* row) {
    for (int k = shift; k < m; ++k) out.v[column][k] = row[o + k] - row[o + k - 1];
  };
  for (const PlanEntry& e : plan.pp) differenced(e.column, s.projected[3 * e.a + e.axis]);
  for (size_t i = 0; i < plan.pdp.size(); ++i) differenced(plan.pdp[i].column, s.pdp[i].data());
  for (size_t i = 0; i < plan.lap.size(); ++i) differenced(plan.lap[i].column, s.lap[i].data());
  for (const PlanEntry& e : plan.relative) {
    const double* a = s.projected[3 * e.a + e.axis] + o;
    const double* c = s.projected[3 * e.b + e.axis] + o;
    for (int k = 0; k < m; ++k) out.v[e.column][k] = a[k] - c[k];
  }
  // Global velocity: forward difference of the pelvis on the frame's axes.
  const int pelvis = 3 * index(Joint::pelvis);
  const int last = b.f0 + m == b.end ? m - 1 : m;  // the sequence's last frame is patched
  for (const PlanEntry& e : plan.gvp)
    for (int k = 0; k < last; ++k) {
      const int t = o + k;
      double v = 0;
      for (int c = 0; c < 3; ++c) v += (s.x[pelvis + c][t + 1] - s.x[pelvis + c][t]) * s.axis[e.axis][c][t];
      out.v[e.column][k] = v;
    }
  if (shift) {  // the sequence's first frame takes frame 1's change
    for (const PlanEntry& e : plan.pp) out.v[e.column][0] = s.projected[3 * e.a + e.axis][1] - s.projected[3 * e.a + e.axis][0];
    for (size_t i = 0; i < plan.pdp.size(); ++i) out.v[plan.pdp[i].column][0] = s.pdp[i][1] - s.pdp[i][0];
    for (size_t i = 0; i < plan.lap.size(); ++i) out.v[plan.lap[i].column][0] = s.lap[i][1] - s.lap[i][0];
  }
  if (last < m) {  // the sequence's last frame takes the velocity of the frame before
    const int t = o + m - 2;
    for (const PlanEntry& e : plan.gvp) {
      double v = 0;
      for (int c = 0; c < 3; ++c) v += (s.x[pelvis + c][t + 1] - s.x[pelvis + c][t]) * s.axis[e.axis][c][t];
      out.v[e.column][m - 1] = v;
    }
  }
}

// The release differences its float32 pair projections and limb angles in
// float32: the exact difference of two floats rounded once.
void round_release_changes(const PhrasePlan& plan, int m, BlockValues& out) {
  for (const auto* entries : {&plan.pdp, &plan.lap})
    for (const PlanEntry& e : *entries)
      for (int k = 0; k < m; ++k) out.v[e.column][k] = static_cast<float>(out.v[e.column][k]);
}

// Classes (and indicators) of the block's rows. Classes are taken column by
// column, branch-free (signs of real motion are unpredictable) and
// vectorised, then transposed into rows as bytes.
KPE_VECTOR_CLONES
void write_rows(const BlockValues& values, int m, double threshold, int8_t* kp, float* indicators) {
  alignas(64) int8_t classes[kNumPhrases][kBlock];
  for (int c = 0; c < kNumPhrases; ++c)
    for (int k = 0; k < kBlock; ++k) {
      const double v = values.v[c][k];
      classes[c][k] = static_cast<int8_t>((v >= threshold) - (v <= -threshold));
    }
  for (int k = 0; k < m; ++k)
    for (int c = 0; c < kNumPhrases; ++c) kp[k * kNumPhrases + c] = classes[c][k];
  if (indicators)
    for (int k = 0; k < m; ++k)
      for (int c = 0; c < kNumPhrases; ++c) indicators[k * kNumPhrases + c] = static_cast<float>(values.v[c][k]);
}

struct WorkItem {
  int64_t first, last;  // frame range within the view, [first, last)
  int64_t begin, end;   // its sequence's frame range
};

std::vector<WorkItem> split_work(const MotionView& view) {
  std::vector<WorkItem> items;
  const int64_t base = view.offsets.front();
  for (int64_t n = 0; n < view.sequences(); ++n) {
    const int64_t begin = view.offsets[n] - base, end = view.offsets[n + 1] - base;
    for (int64_t f = begin; f < end; f += kFramesPerItem)
      items.push_back({f, std::min(end, f + kFramesPerItem), begin, end});
  }
  return items;
}

class ItemExtractor {
 public:
  ItemExtractor(const PhrasePlan& plan, const ExtractSettings& settings)
      : plan_(plan), settings_(settings), state_(plan) {
    for (const PlanEntry& e : plan.lap) limbs_.push_back(limb_vectors(static_cast<Limb>(e.limb)));
  }

  void run(const WorkItem& item, const float* joints, KpOutput out) {
    for (int64_t f0 = item.first; f0 < item.last; f0 += kBlock) {
      const int64_t m = std::min<int64_t>(kBlock, item.last - f0);
      // State frames: the frame before (or frame 1 at a sequence start) and after.
      const int64_t s0 = std::max(item.begin, f0 - 1);
      const int64_t s1 = std::min(item.end - 1, std::max(f0 + m, s0 + 1));
      evaluate_state(joints + s0 * kCoords, static_cast<int>(s1 - s0 + 1), plan_, limbs_, settings_.profile, state_);
      evaluate_columns({f0, m, s0, item.begin, item.end}, plan_, state_, values_);
      if (settings_.profile == Profile::official) round_release_changes(plan_, static_cast<int>(m), values_);
      write_rows(values_, static_cast<int>(m), settings_.threshold, out.kp + f0 * kNumPhrases,
                 out.indicators ? out.indicators + f0 * kNumPhrases : nullptr);
    }
  }

 private:
  const PhrasePlan& plan_;
  const ExtractSettings& settings_;
  std::vector<LimbVectors> limbs_;
  BlockState state_;
  BlockValues values_;
};

}  // namespace

CpuExtractor::CpuExtractor(ExtractSettings settings, ThreadPool& pool)
    : settings_(std::move(settings)), pool_(pool) {
  check_settings(settings_);
}

void CpuExtractor::extract(const MotionView& view, KpOutput out) {
  check_extractable(view);
  const PhrasePlan plan = make_phrase_plan(Catalog::get(settings_.profile), settings_.available);
  const std::vector<WorkItem> items = split_work(view);
  // One lane per thread, each with one ItemExtractor taking items as they
  // come: an extractor's block buffers are ~100 KB to zero, too much to set up
  // again for every (often short) item.
  std::atomic<size_t> next{0};
  const int64_t lanes = std::min<int64_t>(pool_.threads(), static_cast<int64_t>(items.size()));
  pool_.parallel_for(lanes, 1, [&](int64_t, int64_t) {
    auto extractor = std::make_unique<ItemExtractor>(plan, settings_);
    for (size_t i = next++; i < items.size(); i = next++) extractor->run(items[i], view.joints, out);
  });
}

}  // namespace kpe
