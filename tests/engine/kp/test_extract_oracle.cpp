// CpuExtractor against a naive float64 oracle written straight from the
// Kinematic Phrase formulas (plain doubles, one phrase at a time, none of the
// engine's evaluation code, and limb vectors from the released code's own
// named segments, not the engine's limb table), on synthetic walks, uniform random joints, poses
// hovering around the threshold and, when present, real HumanML3D clips.
// Classes must agree wherever the oracle is farther than 1e-6 from the
// threshold; indicators within 1e-5 (the official limb angle, float32 as the
// released code computes it, also within its float32 error).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/npy.h"
#include "engine/kp/catalog.h"
#include "engine/motion/joints.h"
#include "engine/kp/extract_cpu.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/conform.h"
#include "engine/motion/skeleton.h"
#include "engine/motion/synthetic_motion.h"
#include "tests/engine/kp/released_limbs.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Catalog;
using kpe::Joint;
using kpe::kNumJoints;
using kpe::kNumPhrases;
using kpe::Limb;
using kpe::Phrase;
using kpe::PhraseType;
using kpe::Profile;
using kpe_test::kProfiles;
using kpe_test::limb_def;
using kpe_test::LimbDef;
using kpe_test::KpResult;
using kpe_test::run_cpu;

constexpr double kClassMargin = 1e-6;
constexpr double kIndicatorTol = 1e-5;

// ---- the oracle -----------------------------------------------------------

struct D3 {
  double x, y, z;
};
D3 sub(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double length(D3 a) { return std::sqrt(dot(a, a)); }
D3 unit(D3 a) {
  const double n = length(a);
  return {a.x / n, a.y / n, a.z / n};
}

// One sequence [T, 17, 3] -> [T, 392] float64 indicators.
class Oracle {
 public:
  Oracle(const float* joints, int64_t frames, Profile profile)
      : x_(joints), T_(frames), profile_(profile) {}

  D3 at(int64_t i, Joint j) const {
    const float* p = x_ + (i * kNumJoints + kpe::index(j)) * 3;
    return {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])};
  }

  D3 axis(int64_t i, kpe::Axis a) const {
    const D3 up{0, 0, 1};
    const D3 right = unit(sub(at(i, Joint::right_hip), at(i, Joint::left_hip)));
    if (a == kpe::Axis::up) return up;
    if (a == kpe::Axis::right) return right;
    return unit(cross(up, right));
  }

  // The per-frame quantity whose change a differenced type classifies.
  double level(const Phrase& p, int64_t i) const {
    switch (p.type) {
      case PhraseType::pp:
        return dot(sub(at(i, p.a), at(i, Joint::pelvis)), axis(i, p.axis));
      case PhraseType::pdp: {
        const D3 d = sub(at(i, p.a), at(i, p.b));
        if (profile_ == Profile::paper) return length(d);
        const double k = 1.0 / std::sqrt(3.0);
        return d.x * k + d.y * k + d.z * k;
      }
      case PhraseType::lap: {
        const LimbDef l = limb_def(p.limb);
        const D3 v1 = sub(at(i, l.v1a), at(i, l.v1b));
        const D3 v2 = sub(at(i, l.v2a), at(i, l.v2b));
        // official: the released arccos(<v1, v2 / |v2|> / (|v1| + 1e-8)).
        const double c = profile_ == Profile::paper ? dot(v1, v2) / (length(v1) * length(v2))
                                                    : dot(v1, unit(v2)) / (length(v1) + 1e-8);
        return std::acos(std::max(-1.0, std::min(1.0, c)));
      }
      default: return 0.0;
    }
  }

  // How far the official profile's float32 limb angle (the release's
  // arithmetic) may be from this float64 one: its cosine carries a few
  // float32 roundings (~5e-7 at most), which arccos magnifies by 1 / sin of
  // the angle, up to sqrt(2 * 5e-7) at a straight or folded limb. 0 for
  // every other cell.
  double float32_slack(const Phrase& p, int64_t i) const {
    if (profile_ != Profile::official || p.type != PhraseType::lap) return 0.0;
    const int64_t k = i == 0 ? 1 : i;
    const double cosine_error = 5e-7;
    auto angle_error = [&](int64_t frame) {
      const double sine = std::sin(level(p, frame));
      return std::min(cosine_error / std::max(sine, 1e-30), std::sqrt(2 * cosine_error)) + 3e-7;
    };
    return angle_error(k) + angle_error(k - 1);
  }

  double value(const Phrase& p, int64_t i) const {
    switch (p.type) {
      case PhraseType::pp:
      case PhraseType::pdp:
      case PhraseType::lap: {
        const int64_t k = i == 0 ? 1 : i;
        return level(p, k) - level(p, k - 1);
      }
      case PhraseType::prpp:
      case PhraseType::lop:
        return dot(sub(at(i, p.a), at(i, p.b)), axis(i, p.axis));
      case PhraseType::gvp: {
        const int64_t k = i == T_ - 1 ? T_ - 2 : i;
        return dot(sub(at(k + 1, Joint::pelvis), at(k, Joint::pelvis)), axis(k, p.axis));
      }
    }
    return 0.0;
  }

 private:
  const float* x_;
  int64_t T_;
  Profile profile_;
};

// Indicators [frames, 392] and each one's float32 slack (Oracle::float32_slack).
struct OracleValues {
  std::vector<double> value, slack;
};

OracleValues oracle_batch(const kpe::MotionBatch& batch, Profile profile) {
  const Catalog& catalog = Catalog::get(profile);
  OracleValues out;
  out.value.resize(static_cast<size_t>(batch.frames()) * kNumPhrases);
  out.slack.resize(out.value.size());
  for (int64_t n = 0; n < batch.sequences(); ++n) {
    const int64_t begin = batch.offsets[n], frames = batch.offsets[n + 1] - begin;
    const Oracle oracle(batch.joints.data() + begin * kNumJoints * 3, frames, profile);
    for (int64_t i = 0; i < frames; ++i)
      for (int c = 0; c < kNumPhrases; ++c) {
        out.value[(begin + i) * kNumPhrases + c] = oracle.value(catalog[c], i);
        out.slack[(begin + i) * kNumPhrases + c] = oracle.float32_slack(catalog[c], i);
      }
  }
  return out;
}

// ---- comparison -----------------------------------------------------------

struct Tally {
  int64_t checked = 0, near_threshold = 0, nonzero = 0;
  int64_t zeros() const { return checked - nonzero; }
};

Tally compare(const kpe::MotionBatch& batch, Profile profile, double threshold,
              const std::vector<uint8_t>& available = {}) {
  const Catalog& catalog = Catalog::get(profile);
  const OracleValues expected = oracle_batch(batch, profile);
  const KpResult r = run_cpu(batch, profile, threshold, available, 2);
  Tally tally;
  int failures = 0;
  for (int64_t f = 0; f < batch.frames() && failures < 20; ++f) {
    for (int c = 0; c < kNumPhrases; ++c) {
      if (!available.empty() && !available[c]) {
        if (r.cls(f, c) != 0 || r.ind(f, c) != 0.0f) {
          ADD_FAILURE() << "unavailable " << catalog[c].id() << " row " << f << " not 0";
          ++failures;
        }
        continue;
      }
      const double o = expected.value[f * kNumPhrases + c], slack = expected.slack[f * kNumPhrases + c];
      if (!(std::fabs(r.ind(f, c) - o) <= kIndicatorTol + slack)) {
        ADD_FAILURE() << catalog[c].id() << " row " << f << ": indicator " << r.ind(f, c)
                      << " oracle " << o;
        ++failures;
      }
      if (std::fabs(std::fabs(o) - threshold) <= kClassMargin + slack) {
        ++tally.near_threshold;
        continue;
      }
      ++tally.checked;
      const int want = kpe_test::class_of(o, threshold);
      tally.nonzero += want != 0;
      if (r.cls(f, c) != want) {
        ADD_FAILURE() << catalog[c].id() << " row " << f << ": class " << int(r.cls(f, c))
                      << " oracle " << want << " (" << o << ", threshold " << threshold << ")";
        ++failures;
      }
    }
  }
  return tally;
}

// A comparison says something only about the cells it decided. The band
// left undecided, 1e-6 on either side of +-threshold, is 4e-6 wide; smooth
// or random motion spreads its indicators over millimetres at least (a
// density of at most ~100 per metre), which puts well under 0.1% of the cells
// in it (every test here measures under 0.25%, the poses built to hover at the
// threshold included). Fewer than 99% decided means the data degenerated.
void expect_mostly_decided(const Tally& t, int64_t cells) {
  EXPECT_GT(t.checked, cells * 99 / 100) << t.near_threshold << " cells near the threshold";
}

// The engine's walkers, as SyntheticCorpus states it: nearly every cell
// decided, and more than half of each row nonzero (the 266 relative
// positions of distinct joints are millimetres apart or more).
void expect_walker_coverage(const Tally& t, int64_t frames) {
  EXPECT_GT(t.checked, frames * 380);
  EXPECT_GT(t.nonzero, frames * 200);
}

// Uniform random joints in [-1, 1]^3, every frame independent.
kpe::MotionBatch uniform_batch(uint64_t seed, const std::vector<int>& lengths) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  kpe::MotionBatch batch;
  for (size_t n = 0; n < lengths.size(); ++n) {
    std::vector<float> joints(static_cast<size_t>(lengths[n]) * kNumJoints * 3);
    for (float& v : joints) v = static_cast<float>(u(rng));
    batch.append("uniform" + std::to_string(n), joints);
  }
  return batch;
}

// A fixed pose plus per-frame noise of scale `sigma`, so that many frame to
// frame changes land near a threshold of the same order.
kpe::MotionBatch hovering_batch(uint64_t seed, double sigma, int sequences, int frames) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> yaw(-3.14159, 3.14159);
  kpe::MotionBatch batch;
  for (int n = 0; n < sequences; ++n) {
    const kpe_test::Pose pose = kpe_test::yawed(kpe_test::base_pose(), yaw(rng));
    std::vector<kpe_test::Pose> poses;
    for (int i = 0; i < frames; ++i) {
      kpe_test::Pose p = pose;
      for (auto& v : p.x)
        for (double& c : v) c += noise(rng);
      poses.push_back(p);
    }
    batch.append("hover" + std::to_string(n), kpe_test::to_floats(poses));
  }
  return batch;
}

// Smooth random motion: a random pose drifting by random steps.
kpe::MotionBatch drifting_batch(uint64_t seed, int sequences, int frames, double step) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(0.0, step);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  kpe::MotionBatch batch;
  for (int n = 0; n < sequences; ++n) {
    kpe_test::Pose p = kpe_test::base_pose();
    for (auto& v : p.x)
      for (double& c : v) c += u(rng);
    std::vector<kpe_test::Pose> poses;
    for (int i = 0; i < frames; ++i) {
      for (auto& v : p.x)
        for (double& c : v) c += d(rng);
      poses.push_back(p);
    }
    batch.append("drift" + std::to_string(n), kpe_test::to_floats(poses));
  }
  return batch;
}

std::string pname(Profile p) { return std::string(kpe::profile_id(p)); }

// ---- tests ----------------------------------------------------------------

TEST(Oracle, SyntheticCorpus) {
  const kpe::MotionBatch corpus = kpe::synthetic_corpus({48, 30, 300, 11});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    expect_walker_coverage(compare(corpus, profile, kpe::default_threshold(profile)), corpus.frames());
  }
}

TEST(Oracle, SyntheticCorpusOtherThreshold) {
  // The threshold is a setting independent of the profile: each profile at
  // both defaults, its own and the other's.
  const kpe::MotionBatch corpus = kpe::synthetic_corpus({12, 2, 120, 5});
  const int64_t cells = corpus.frames() * kNumPhrases;
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Tally fine = compare(corpus, profile, 1e-4);
    const Tally coarse = compare(corpus, profile, 1e-3);
    expect_walker_coverage(fine, corpus.frames());
    expect_walker_coverage(coarse, corpus.frames());
    // The threshold must take effect: every cell with 1e-4 <= |indicator| <
    // 1e-3 turns from +-1 into 0. The walkers' slow parts (standing
    // stretches, bobbing, the far ends of the gait) move by tenths of a
    // millimetre per frame in many columns, so over 1% of all cells lie
    // there (5% measured on this corpus).
    EXPECT_GT(coarse.zeros() - fine.zeros(), cells / 100);
  }
}

TEST(Oracle, UniformRandomJoints) {
  const kpe::MotionBatch batch = uniform_batch(2024, {2, 3, 17, 64, 2, 200, 5});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Tally t = compare(batch, profile, kpe::default_threshold(profile));
    EXPECT_GT(t.checked, batch.frames() * 390);
    EXPECT_GT(t.nonzero, batch.frames() * 380);
  }
}

TEST(Oracle, SmoothDriftingPoses) {
  const double step = 0.004;
  const kpe::MotionBatch batch = drifting_batch(77, 6, 150, step);
  const int64_t cells = batch.frames() * kNumPhrases;
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const double threshold = kpe::default_threshold(profile);
    const Tally t = compare(batch, profile, threshold);
    expect_mostly_decided(t, cells);
    // Each coordinate takes Gaussian steps of sd `step`, so a frame-to-frame
    // change of a joint relative to another has sd ~ step * sqrt(2) and a
    // density near 0 of ~ 1 / (step * sqrt(2) * sqrt(2 pi)) ~ 70 per metre:
    // a differenced cell is 0 with probability ~ 2 * threshold * 70 (1.4% at
    // 1e-4, 14% at 1e-3). The 126 differenced columns are a third of a row,
    // and the relative positions (offsets of +-0.3 m drifting by ~0.07 m)
    // are rarely within 1e-3 of 0: zeros are ~0.5% (paper) and ~4.5%
    // (official) of the cells (0.7% and 4.5% measured). The bounds leave a
    // factor of two or more: zeros there, but no more than 10%.
    const double expected_zero_fraction = 126.0 / kNumPhrases * 2 * threshold * 70;
    EXPECT_GT(t.zeros(), cells * expected_zero_fraction / 2);
    EXPECT_GT(t.nonzero, cells * 9 / 10);
  }
}

TEST(Oracle, PosesNearTheThreshold) {
  for (Profile profile : kProfiles) {
    const double threshold = kpe::default_threshold(profile);
    SCOPED_TRACE(pname(profile));
    const kpe::MotionBatch batch = hovering_batch(99, threshold, 8, 120);
    const Tally t = compare(batch, profile, threshold);
    // Many differenced values really are close to the threshold, and most of
    // them are still decided.
    int64_t differenced_rows = 0;
    for (const Phrase& p : Catalog::get(profile).phrases())
      differenced_rows += p.type == PhraseType::pp || p.type == PhraseType::pdp ||
                          p.type == PhraseType::lap || p.type == PhraseType::gvp;
    differenced_rows *= batch.frames();
    EXPECT_GT(t.checked, batch.frames() * 380);
    EXPECT_GT(t.nonzero, differenced_rows / 4);
    EXPECT_GT(t.checked - t.nonzero, 0);  // some zeros too
    EXPECT_GT(t.near_threshold, 0);
  }
}

// Per-frame steps of exactly threshold * (1 +- a few percent) on every axis.
TEST(Oracle, StepsJustAroundTheThreshold) {
  for (Profile profile : kProfiles) {
    const double threshold = kpe::default_threshold(profile);
    SCOPED_TRACE(pname(profile));
    kpe::MotionBatch batch;
    int n = 0;
    for (double factor : {0.9, 0.97, 0.99, 1.01, 1.03, 1.1, -0.97, -1.03}) {
      const double step = factor * threshold;
      std::vector<kpe_test::Pose> poses;
      for (int i = 0; i < 8; ++i) {
        kpe_test::Pose p = kpe_test::translated(kpe_test::base_pose(), {step * i, step * i, step * i});
        p[Joint::left_wrist][2] += step * i;
        p[Joint::right_knee][0] += step * i;
        poses.push_back(p);
      }
      batch.append("step" + std::to_string(n++), kpe_test::to_floats(poses));
    }
    expect_mostly_decided(compare(batch, profile, threshold), batch.frames() * kNumPhrases);
    // By hand: pp left wrist ud and the three global velocities (the body
    // faces +y, so right, forward and up are x, y and z) are the step, class
    // +-1 beyond the threshold.
    const KpResult r = run_cpu(batch, profile, threshold);
    const int expected[] = {0, 0, 0, 1, 1, 1, 0, -1};
    for (const char* id : {"pp:left_wrist:ud", "gvp:rl", "gvp:fb", "gvp:ud"}) {
      const int c = kpe_test::column(profile, id);
      for (int s = 0; s < 8; ++s)
        for (int i = 0; i < 8; ++i) EXPECT_EQ(r.cls(s * 8 + i, c), expected[s]) << id << " " << s << " " << i;
    }
  }
}

TEST(Oracle, ThreadsGiveIdenticalOutput) {
  // One long sequence split into several work items, many short ones.
  kpe::MotionBatch batch = kpe::synthetic_corpus({40, 2, 90, 3});
  batch.append("long", kpe::synthetic_walk(7001, 8));
  const kpe::MotionBatch more = kpe::synthetic_corpus({30, 30, 300, 4});
  for (int64_t n = 0; n < more.sequences(); ++n)
    batch.append(more.names[n],
                 std::span<const float>(more.joints.data() + more.offsets[n] * kNumJoints * 3,
                                        (more.offsets[n + 1] - more.offsets[n]) * kNumJoints * 3));
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const double threshold = kpe::default_threshold(profile);
    const KpResult one = run_cpu(batch, profile, threshold, {}, 1);
    for (int threads : {2, 3, 0}) {
      const KpResult many = run_cpu(batch, profile, threshold, {}, threads);
      EXPECT_EQ(0, std::memcmp(one.kp.data(), many.kp.data(), one.kp.size())) << threads;
      EXPECT_EQ(0, std::memcmp(one.indicators.data(), many.indicators.data(),
                               one.indicators.size() * sizeof(float)))
          << threads;
    }
    // And the single-threaded output is the oracle's.
    expect_walker_coverage(compare(batch, profile, threshold), batch.frames());
  }
}

TEST(Oracle, Humanml3dClips) {
  const auto samples = kpe_test::humanml3d_samples();
  if (samples.empty()) GTEST_SKIP() << "no humanml3d samples under " << kpe_test::shared_dir();
  const kpe::Skeleton& skeleton = kpe::skeleton_by_name("humanml3d");
  kpe::MotionBatch batch;
  for (const auto& path : samples) {
    const auto npy = kpe::read_npy_file<float>(path.string());
    ASSERT_EQ(npy.shape.size(), 3u);
    ASSERT_EQ(npy.shape[1], 22);
    ASSERT_EQ(npy.shape[2], 3);
    const auto kp = kpe::conform_sequence(skeleton, npy.data.data(), npy.shape[0], 22,
                                          kpe::SourceFormat{20, kpe::UpAxis::y, 1});
    ASSERT_EQ(static_cast<int64_t>(kp.size()),
              kpe::resampled_length(npy.shape[0], 20.0) * kNumJoints * 3);
    batch.append(path.stem().string(), kp);
  }
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const auto available = kpe::phrase_availability(skeleton, Catalog::get(profile));
    const Tally t = compare(batch, profile, kpe::default_threshold(profile), available);
    EXPECT_GT(t.checked, batch.frames() * 350);
    EXPECT_GT(t.nonzero, batch.frames() * 150);
    // The bounds hold at either threshold (the default is one of them).
    for (double threshold : {1e-4, 1e-3}) {
      const Tally at = compare(batch, profile, threshold, available);
      EXPECT_GT(at.checked, batch.frames() * 350) << threshold;
      EXPECT_GT(at.nonzero, batch.frames() * 150) << threshold;
    }
  }
}

}  // namespace
