// Extraction's rules of whole sequences and batches, on motions whose
// classes are known in closed form: the first and last frames, two-frame
// sequences, a long periodic one, no leakage between the sequences of a
// batch, unavailable columns, the threshold, sequences too short to
// extract, degenerate hips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/kp/catalog.h"
#include "engine/kp/extract.h"
#include "engine/kp/extract_cpu.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/skeleton.h"
#include "engine/motion/synthetic_motion.h"
#include "tests/engine/kp/closed_form_support.h"
#include "tests/support/engine_test_support.h"

namespace {

using namespace kpe_test::closed_form;

TEST(ClosedForm, FirstAndLastFrameRules) {
  const double wrist_z[] = {0.0, 0.01, 0.0, 0.0};
  const double body_y[] = {0.0, 0.01, 0.01, -0.01};
  const auto poses = motion(4, [&](int i) {
    Pose p = kpe_test::translated(base_pose(), {0.0, body_y[i], 0.0});
    p[Joint::left_wrist][2] += wrist_z[i];
    return p;
  });
  const auto batch = batch_of({poses});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    const int ud = column(catalog, "pp:left_wrist:ud");
    const int expected_pp[] = {1, 1, -1, 0};
    const double value_pp[] = {0.01, 0.01, -0.01, 0.0};
    const int fb = column(catalog, "gvp:fb");
    const int expected_gvp[] = {1, 0, -1, -1};
    const double value_gvp[] = {0.01, 0.0, -0.02, -0.02};
    for (int f = 0; f < 4; ++f) {
      EXPECT_EQ(r.cls(f, ud), expected_pp[f]) << f;
      EXPECT_NEAR(r.ind(f, ud), value_pp[f], kTol) << f;
      EXPECT_EQ(r.cls(f, fb), expected_gvp[f]) << f;
      EXPECT_NEAR(r.ind(f, fb), value_gvp[f], kTol) << f;
    }
    // Frame 0 copies frame 1 exactly for every differenced column, and the
    // last frame copies the one before for every GVP column.
    for (int c = 0; c < kNumPhrases; ++c) {
      const PhraseType t = catalog[c].type;
      if (t == PhraseType::pp || t == PhraseType::pdp || t == PhraseType::lap) {
        EXPECT_EQ(r.ind(0, c), r.ind(1, c)) << catalog[c].id();
        EXPECT_EQ(r.cls(0, c), r.cls(1, c)) << catalog[c].id();
      }
      if (t == PhraseType::gvp) {
        EXPECT_EQ(r.ind(3, c), r.ind(2, c)) << catalog[c].id();
        EXPECT_EQ(r.cls(3, c), r.cls(2, c)) << catalog[c].id();
      }
    }
  }
}

TEST(ClosedForm, TwoFrames) {
  const auto poses = motion(2, [&](int i) {
    Pose p = kpe_test::translated(base_pose(), {0.0, 0.02 * i, 0.0});
    p[Joint::left_wrist][2] += 0.01 * i;
    return p;
  });
  const auto batch = batch_of({poses});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    const int ud = column(catalog, "pp:left_wrist:ud");
    const int fb = column(catalog, "gvp:fb");
    for (int f = 0; f < 2; ++f) {
      EXPECT_EQ(r.cls(f, ud), 1);
      EXPECT_NEAR(r.ind(f, ud), 0.01, kTol);
      EXPECT_EQ(r.cls(f, fb), 1);
      EXPECT_NEAR(r.ind(f, fb), 0.02, kTol);
      EXPECT_EQ(r.cls(f, column(catalog, "gvp:rl")), 0);
      EXPECT_EQ(r.cls(f, column(catalog, "lap:left_arm")), -1);
    }
    expect_quiet(r, 2, catalog, PhraseType::pp, {ud});
  }
}

// Triangle wave: rises by 1 per frame for `half` frames, then falls.
int tri(int64_t i, int half) {
  const int m = static_cast<int>(i % (2 * half));
  return m <= half ? m : 2 * half - m;
}

// 200,000 frames (many work items of any size): right wrist height, left
// elbow angle and body position each follow a triangle wave of a different
// period; every row must equal the periodic closed form.
TEST(ClosedForm, VeryLongPeriodicSequence) {
  const int64_t T = 200000;
  const Pose base = base_pose();
  std::vector<float> joints(static_cast<size_t>(T) * kNumJoints * 3);
  for (int64_t i = 0; i < T; ++i) {
    Pose p = kpe_test::translated(base, {0.0, 0.02 * tri(i, 7), 0.0});
    p[Joint::right_wrist][2] += 0.01 * tri(i, 10);
    const double theta = 2.0 + 0.02 * tri(i, 15);
    p[Joint::left_wrist] = p[Joint::left_elbow] + 0.25 * Vec{std::cos(theta), 0.0, std::sin(theta)};
    float* dst = &joints[static_cast<size_t>(i) * kNumJoints * 3];
    for (int j = 0; j < kNumJoints; ++j)
      for (int a = 0; a < 3; ++a) dst[j * 3 + a] = static_cast<float>(p.x[j][a]);
  }
  kpe::MotionBatch batch;
  batch.append("long", joints);
  // Class of the change ending at frame i >= 1 of a triangle wave.
  auto rising = [](int64_t i, int half) {
    const int m = static_cast<int>(i % (2 * half));
    return (m >= 1 && m <= half) ? 1 : -1;
  };
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile, kpe::default_threshold(profile), {}, 2, false);
    const int rw_ud = column(catalog, "pp:right_wrist:ud");
    const int rw_rl = column(catalog, "pp:right_wrist:rl");
    const int rw_fb = column(catalog, "pp:right_wrist:fb");
    const int arm = column(catalog, "lap:left_arm");
    const int gvp_fb = column(catalog, "gvp:fb");
    const int gvp_rl = column(catalog, "gvp:rl");
    const int gvp_ud = column(catalog, "gvp:ud");
    std::vector<int> still_pp;
    for (int c = 0; c < catalog.size(); ++c) {
      const Phrase& p = catalog[c];
      if (p.type == PhraseType::pp && p.a != Joint::left_wrist && p.a != Joint::right_wrist)
        still_pp.push_back(c);
    }
    std::vector<int> still_lap;
    for (const char* id : {"lap:left_leg", "lap:left_upper_arm", "lap:left_thigh", "lap:right_leg",
                           "lap:right_upper_arm", "lap:right_thigh"})
      still_lap.push_back(column(catalog, id));
    int64_t bad = 0;
    for (int64_t f = 0; f < T && bad < 20; ++f) {
      const int64_t d = std::max<int64_t>(f, 1);
      const int64_t v = std::min<int64_t>(f, T - 2);
      const int e_ud = rising(d, 10), e_arm = rising(d, 15);
      const int e_gvp = (v % 14) < 7 ? 1 : -1;
      auto check = [&](int c, int expected) {
        if (r.cls(f, c) != expected) {
          ADD_FAILURE() << catalog[c].id() << " frame " << f << ": " << int(r.cls(f, c))
                        << " != " << expected;
          ++bad;
        }
      };
      check(rw_ud, e_ud);
      check(rw_rl, 0);
      check(rw_fb, 0);
      check(arm, e_arm);
      check(gvp_fb, e_gvp);
      check(gvp_rl, 0);
      check(gvp_ud, 0);
      for (int c : still_pp) check(c, 0);
      for (int c : still_lap) check(c, 0);
    }
    EXPECT_EQ(bad, 0);
  }
}

// Several sequences in one batch: each sequence's first frame uses its own
// frame 1 and its last GVP frame its own frame before, never a neighbour.
TEST(ClosedForm, BatchHasNoLeakageBetweenSequences) {
  struct Spec {
    int frames;
    double wrist_z0, wrist_step;  // right wrist height offset and change per frame
    double body_y0, body_step;    // body position along +y (forward)
  };
  const Spec specs[] = {
      {6, 0.0, 0.01, 0.0, 0.02},     // rising, forwards
      {5, 0.5, -0.01, -3.0, -0.02},  // starts far above and behind; falling, backwards
      {2, 0.0, 0.0, 2.0, 0.0},       // still
      {7, -0.3, 0.01, 0.0, 0.02},    // starts far below; rising, forwards
  };
  std::vector<std::vector<Pose>> sequences;
  for (const Spec& s : specs)
    sequences.push_back(motion(s.frames, [&](int i) {
      Pose p = kpe_test::translated(base_pose(), {0.0, s.body_y0 + s.body_step * i, 0.0});
      p[Joint::right_wrist][2] += s.wrist_z0 + s.wrist_step * i;
      return p;
    }));
  const auto batch = batch_of(sequences);
  ASSERT_EQ(batch.frames(), 20);
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    const int ud = column(catalog, "pp:right_wrist:ud");
    const int fb = column(catalog, "gvp:fb");
    int64_t f = 0;
    for (const Spec& s : specs)
      for (int i = 0; i < s.frames; ++i, ++f) {
        EXPECT_EQ(r.cls(f, ud), kpe_test::class_of(s.wrist_step, 1e-3)) << "row " << f;
        EXPECT_NEAR(r.ind(f, ud), s.wrist_step, kTol) << "row " << f;
        EXPECT_EQ(r.cls(f, fb), kpe_test::class_of(s.body_step, 1e-3)) << "row " << f;
        EXPECT_NEAR(r.ind(f, fb), s.body_step, kTol) << "row " << f;
        EXPECT_EQ(r.cls(f, column(catalog, "gvp:ud")), 0) << "row " << f;
      }
    // A view of sequences 1 and 2 alone (its first offset is not 0) gives
    // the same rows as the whole batch.
    const kpe::MotionView sub{batch.joints.data() + batch.offsets[1] * kNumJoints * 3,
                              std::span<const int64_t>(batch.offsets).subspan(1, 3)};
    ASSERT_EQ(sub.frames(), 7);
    const KpResult rs = run_cpu(sub, profile, kpe::default_threshold(profile));
    for (int64_t g = 0; g < 7; ++g)
      for (int c = 0; c < kNumPhrases; ++c) {
        ASSERT_EQ(rs.cls(g, c), r.cls(6 + g, c)) << catalog[c].id() << " row " << g;
        ASSERT_EQ(rs.ind(g, c), r.ind(6 + g, c)) << catalog[c].id() << " row " << g;
      }
  }
}

// Columns masked out by settings.available are exactly 0 in both outputs,
// whatever the output buffers held; the others are unaffected by the mask.
TEST(ClosedForm, UnavailableColumnsAreZero) {
  kpe::MotionBatch batch;
  batch.append("a", kpe::synthetic_walk(80, 3));
  batch.append("b", kpe::synthetic_walk(45, 4));
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    std::vector<uint8_t> available =
        kpe::phrase_availability(kpe::skeleton_by_name("smpl"), catalog);
    for (int c = 0; c < kNumPhrases; c += 7) available[c] = 0;
    available[391] = 0;
    const double threshold = kpe::default_threshold(profile);
    const KpResult full = run_cpu(batch, profile, threshold);
    const KpResult masked = run_cpu(batch, profile, threshold, available);
    int64_t nonzero_masked_in_full = 0;
    for (int64_t f = 0; f < batch.frames(); ++f)
      for (int c = 0; c < kNumPhrases; ++c) {
        if (available[c]) {
          ASSERT_EQ(masked.cls(f, c), full.cls(f, c)) << catalog[c].id();
          ASSERT_EQ(masked.ind(f, c), full.ind(f, c)) << catalog[c].id();
        } else {
          nonzero_masked_in_full += full.cls(f, c) != 0;
          ASSERT_EQ(masked.cls(f, c), 0) << catalog[c].id() << " frame " << f;
          ASSERT_EQ(masked.ind(f, c), 0.0f) << catalog[c].id() << " frame " << f;
          ASSERT_FALSE(std::signbit(masked.ind(f, c))) << catalog[c].id();
        }
      }
    // The mask hides real signal.
    EXPECT_GT(nonzero_masked_in_full, 1000);
  }
}

// 5e-4 m per frame is +1 at threshold 1e-4 and 0 at 1e-3 (either profile).
TEST(ClosedForm, ThresholdSetting) {
  for (double step : {5e-4, -5e-4}) {
    const auto poses = motion(12, [&](int i) {
      Pose p = kpe_test::translated(base_pose(), {0.0, step * i, 0.0});
      p[Joint::left_wrist][2] += step * i;
      return p;
    });
    const auto batch = batch_of({poses});
    for (Profile profile : kProfiles) {
      SCOPED_TRACE(pname(profile) + " step " + std::to_string(step));
      const Catalog& catalog = Catalog::get(profile);
      const int ud = column(catalog, "pp:left_wrist:ud");
      const int fb = column(catalog, "gvp:fb");
      const KpResult fine = run_cpu(batch, profile, 1e-4);
      const KpResult coarse = run_cpu(batch, profile, 1e-3);
      const int sign = step > 0 ? 1 : -1;
      for (int f = 0; f < 12; ++f) {
        EXPECT_EQ(fine.cls(f, ud), sign) << f;
        EXPECT_EQ(coarse.cls(f, ud), 0) << f;
        EXPECT_EQ(fine.cls(f, fb), sign) << f;
        EXPECT_EQ(coarse.cls(f, fb), 0) << f;
        EXPECT_NEAR(fine.ind(f, ud), step, kTol) << f;
        EXPECT_NEAR(coarse.ind(f, ud), step, kTol) << f;
        EXPECT_NEAR(coarse.ind(f, fb), step, kTol) << f;
      }
    }
  }
}

TEST(ClosedForm, ShortSequenceThrowsNamingIt) {
  kpe::MotionBatch batch;
  batch.append("walk", kpe::synthetic_walk(10, 1));
  batch.append("ok2", kpe::synthetic_walk(5, 2));
  batch.append("after", kpe::synthetic_walk(6, 4));
  batch.append("tiny", kpe::synthetic_walk(1, 3));
  batch.append("zero", std::vector<float>{});
  try {
    kpe::check_extractable(kpe::view_of(batch), batch.names);
    ADD_FAILURE() << "no throw";
  } catch (const kpe::Error& e) {
    // The first short sequence is named.
    EXPECT_NE(std::string(e.what()).find("tiny"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("zero"), std::string::npos) << e.what();
  }
  for (Profile profile : kProfiles) {
    std::vector<int8_t> kp(batch.frames() * kNumPhrases);
    kpe::ThreadPool pool(2);
    kpe::CpuExtractor cpu({profile, kpe::default_threshold(profile), {}}, pool);
    try {
      cpu.extract(kpe::view_of(batch), {kp.data(), nullptr});
      ADD_FAILURE() << "no throw";
    } catch (const kpe::Error& e) {
      // Without names the sequence is identified by its index (3).
      EXPECT_NE(std::string(e.what()).find('3'), std::string::npos) << e.what();
    }
  }
  // An empty sequence, and a batch of one single frame.
  kpe::MotionBatch empty;
  empty.append("walk", kpe::synthetic_walk(4, 1));
  empty.append("void", std::vector<float>{});
  EXPECT_THROW(kpe::check_extractable(kpe::view_of(empty), empty.names), kpe::Error);
  kpe::MotionBatch one;
  one.append("one", kpe::synthetic_walk(1, 1));
  std::vector<int8_t> kp(kNumPhrases);
  kpe::ThreadPool single(1);
  kpe::CpuExtractor cpu({Profile::paper, 1e-4, {}}, single);
  EXPECT_THROW(cpu.extract(kpe::view_of(one), {kp.data(), nullptr}), kpe::Error);
  // Two frames are enough.
  kpe::MotionBatch two;
  two.append("two", kpe::synthetic_walk(2, 1));
  EXPECT_NO_THROW(kpe::check_extractable(kpe::view_of(two), two.names));
}

// Coincident hips leave the right and forward axes undefined: no NaN may
// reach the classes or indicators, and the up axis still works.
TEST(ClosedForm, DegenerateHipsGiveNoNaN) {
  const int T = 10;
  const auto poses = motion(T, [&](int i) {
    Pose p = kpe_test::translated(base_pose(), {0.0, 0.0, 0.01 * i});
    p[Joint::right_hip] = p[Joint::left_hip];
    p[Joint::left_wrist][2] += 0.01 * i;
    return p;
  });
  // Also hips that coincide on alternate frames only.
  const auto flicker = motion(T, [&](int i) {
    Pose p = kpe_test::translated(base_pose(), {0.0, 0.02 * i, 0.0});
    if (i % 2) p[Joint::right_hip] = p[Joint::left_hip];
    return p;
  });
  const auto batch = batch_of({poses, flicker});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    for (int64_t f = 0; f < batch.frames(); ++f)
      for (int c = 0; c < kNumPhrases; ++c) {
        ASSERT_TRUE(r.cls(f, c) >= -1 && r.cls(f, c) <= 1) << catalog[c].id();
        ASSERT_TRUE(std::isfinite(r.ind(f, c))) << catalog[c].id() << " frame " << f;
      }
    const int ud = column(catalog, "pp:left_wrist:ud");
    const int gud = column(catalog, "gvp:ud");
    for (int f = 0; f < T; ++f) {
      // The wrist rises 1 cm relative to the pelvis; the body rises 1 cm.
      EXPECT_EQ(r.cls(f, ud), 1) << f;
      EXPECT_NEAR(r.ind(f, ud), 0.01, kTol) << f;
      EXPECT_EQ(r.cls(f, gud), 1) << f;
      EXPECT_NEAR(r.ind(f, gud), 0.01, kTol) << f;
      EXPECT_EQ(r.cls(f, column(catalog, "pp:left_wrist:rl")), 0) << f;
      EXPECT_EQ(r.cls(f, column(catalog, "gvp:fb")), 0) << f;
    }
  }
}

}  // namespace
