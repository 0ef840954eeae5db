#include "engine/extract_cpu.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "engine/error.h"
#include "engine/phrase_plan.h"

namespace kpe {
namespace {

using Vec3 = Eigen::Vector3d;

// Frames per work item: large enough to amortise the state of the frame
// before the range, small enough to balance threads on short corpora.
constexpr int64_t kFramesPerItem = 2048;

Vec3 joint_at(const float* frame, int j) {
  return Vec3(frame[3 * j], frame[3 * j + 1], frame[3 * j + 2]);
}

// A zero vector stays zero (a degenerate pose gives class 0, not NaN).
Vec3 normalized_or_zero(const Vec3& v) {
  const double n = v.norm();
  return n > 0.0 ? Vec3(v / n) : Vec3::Zero();
}

// atan2(|v1 x v2|, v1 . v2) keeps full precision near 0 and pi, where the
// arccos of a cosine loses ~3e-4 rad in float32.
double angle_between(const Vec3& v1, const Vec3& v2) {
  return std::atan2(v1.cross(v2).norm(), v1.dot(v2));
}

// Everything one frame contributes: its egocentric axes, every joint
// projected on them (relative to the pelvis), and the per-frame quantities
// whose change the differenced types (pp, pdp, lap) classify.
struct FrameState {
  Vec3 axes[3];
  double projected[kNumJoints][3];
  std::vector<double> pp, pdp, lap;
};

class FrameEvaluator {
 public:
  FrameEvaluator(const PhrasePlan& plan, Profile profile) : plan_(plan), profile_(profile) {
    for (const PlanEntry& e : plan.lap) limbs_.push_back(limb_vectors(static_cast<Limb>(e.limb)));
  }

#if defined(__x86_64__) && defined(__GNUC__)
  __attribute__((target_clones("avx2", "default")))
#endif
  void evaluate(const float* frame, FrameState& s) const {
    Vec3 x[kNumJoints];
    for (int j = 0; j < kNumJoints; ++j) x[j] = joint_at(frame, j);
    auto at = [&x](Joint j) -> const Vec3& { return x[index(j)]; };
    s.axes[0] = normalized_or_zero(at(Joint::right_hip) - at(Joint::left_hip));
    s.axes[2] = Vec3::UnitZ();
    s.axes[1] = normalized_or_zero(s.axes[2].cross(s.axes[0]));
    for (int j = 0; j < kNumJoints; ++j) {
      const Vec3 q = x[j] - at(Joint::pelvis);
      for (int a = 0; a < 3; ++a) s.projected[j][a] = q.dot(s.axes[a]);
    }
    s.pp.resize(plan_.pp.size());
    for (size_t e = 0; e < plan_.pp.size(); ++e)
      s.pp[e] = s.projected[plan_.pp[e].a][plan_.pp[e].axis];
    s.pdp.resize(plan_.pdp.size());
    const Vec3 diagonal = Vec3::Constant(1.0 / std::sqrt(3.0));
    for (size_t e = 0; e < plan_.pdp.size(); ++e) {
      const Vec3 d = x[plan_.pdp[e].a] - x[plan_.pdp[e].b];
      s.pdp[e] = profile_ == Profile::paper ? d.norm() : d.dot(diagonal);
    }
    s.lap.resize(limbs_.size());
    for (size_t e = 0; e < limbs_.size(); ++e) {
      const LimbVectors& v = limbs_[e];
      s.lap[e] = angle_between(at(v.v1_head) - at(v.v1_tail), at(v.v2_head) - at(v.v2_tail));
    }
  }

 private:
  const PhrasePlan& plan_;
  Profile profile_;
  std::vector<LimbVectors> limbs_;
};

// Classes and indicators of one row from its float64 values, in one pass the
// compiler vectorises (branch-free: signs of real motion are unpredictable).
void write_row(const double* values, double threshold, int8_t* kp, float* indicators) {
  for (int c = 0; c < kNumPhrases; ++c)
    kp[c] = static_cast<int8_t>((values[c] >= threshold) - (values[c] <= -threshold));
  if (indicators)
    for (int c = 0; c < kNumPhrases; ++c) indicators[c] = static_cast<float>(values[c]);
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

// The states of the last three frames evaluated: a row reads at most frames
// f-1, f and f+1, so each frame is evaluated once per work item.
class StateWindow {
 public:
  StateWindow(const FrameEvaluator& evaluator, const float* joints)
      : evaluator_(evaluator), joints_(joints) {}

  const FrameState& at(int64_t f) {
    Slot& slot = slots_[f % 3];
    if (slot.frame != f) {
      evaluator_.evaluate(joints_ + f * kNumJoints * 3, slot.state);
      slot.frame = f;
    }
    return slot.state;
  }

 private:
  struct Slot {
    int64_t frame = -1;
    FrameState state;
  };
  const FrameEvaluator& evaluator_;
  const float* joints_;
  Slot slots_[3];
};

// Built for AVX2 as well as baseline x86-64: the row loops vectorise 4-wide
// there, and the loader picks the clone the CPU supports.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
void extract_item(const WorkItem& item, const float* joints, const PhrasePlan& plan,
                  const ExtractSettings& settings, KpOutput out) {
  const FrameEvaluator evaluator(plan, settings.profile);
  StateWindow window(evaluator, joints);
  const int pelvis = index(Joint::pelvis);
  // Unavailable columns are never written and stay 0.
  double row[kNumPhrases] = {};
  for (int64_t f = item.first; f < item.last; ++f) {
    // Differenced types: frame 0 of a sequence takes frame 1's change.
    const int64_t d = std::max(f, item.begin + 1);
    const FrameState& before = window.at(d - 1);
    const FrameState& after = window.at(d);
    for (size_t e = 0; e < plan.pp.size(); ++e) row[plan.pp[e].column] = after.pp[e] - before.pp[e];
    for (size_t e = 0; e < plan.pdp.size(); ++e) row[plan.pdp[e].column] = after.pdp[e] - before.pdp[e];
    for (size_t e = 0; e < plan.lap.size(); ++e) row[plan.lap[e].column] = after.lap[e] - before.lap[e];
    const FrameState& here = window.at(f);
    const double* projected = &here.projected[0][0];
    for (const PlanEntry& e : plan.relative)
      row[e.column] = projected[3 * e.a + e.axis] - projected[3 * e.b + e.axis];
    // Global velocity is a forward difference: the last frame takes the one before.
    const int64_t v = std::min(f, item.end - 2);
    const Vec3 step = joint_at(joints + (v + 1) * kNumJoints * 3, pelvis) -
                      joint_at(joints + v * kNumJoints * 3, pelvis);
    const FrameState& at_v = window.at(v);
    for (const PlanEntry& e : plan.gvp) row[e.column] = step.dot(at_v.axes[e.axis]);
    write_row(row, settings.threshold, out.kp + f * kNumPhrases,
              out.indicators ? out.indicators + f * kNumPhrases : nullptr);
  }
}

}  // namespace

CpuExtractor::CpuExtractor(ExtractSettings settings, int threads)
    : settings_(std::move(settings)),
      threads_(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())) {
  check_settings(settings_);
}

void CpuExtractor::extract(const MotionView& view, KpOutput out) {
  check_extractable(view);
  const PhrasePlan plan = make_phrase_plan(Catalog::get(settings_.profile), settings_.available);
  const std::vector<WorkItem> items = split_work(view);
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < items.size(); i = next++)
      extract_item(items[i], view.joints, plan, settings_, out);
  };
  const int workers = static_cast<int>(std::min<size_t>(threads_, items.size()));
  std::vector<std::jthread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(worker);
  worker();
}

}  // namespace kpe
