// Extraction on motions whose Kinematic Phrases are known in closed form:
// every expected class and indicator here is computed by hand from the
// motion's definition, for both profiles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/base/error.h"
#include "engine/kp/extract.h"
#include "engine/kp/extract_cpu.h"
#include "engine/motion/skeleton.h"
#include "engine/motion/synthetic_motion.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Catalog;
using kpe::Joint;
using kpe::kNumJoints;
using kpe::kNumPhrases;
using kpe::Phrase;
using kpe::PhraseType;
using kpe::Profile;
using kpe_test::base_pose;
using kpe_test::batch_of;
using kpe_test::column;
using kpe_test::kProfiles;
using kpe_test::KpResult;
using kpe_test::Pose;
using kpe_test::run_cpu;
using kpe_test::Vec;
using kpe_test::operator+;
using kpe_test::operator-;
using kpe_test::operator*;

constexpr double kTol = 1e-6;  // indicator vs closed form
const double kInvSqrt3 = 1.0 / std::sqrt(3.0);

std::vector<Pose> motion(int frames, const std::function<Pose(int)>& at) {
  std::vector<Pose> out;
  for (int i = 0; i < frames; ++i) out.push_back(at(i));
  return out;
}

std::string pname(Profile p) { return std::string(kpe::profile_id(p)); }

bool is_type(const Phrase& p, PhraseType t) { return p.type == t; }

// Every column of `type` other than those in `except` is class 0 with a
// near-zero indicator on every frame.
void expect_quiet(const KpResult& r, int64_t frames, const Catalog& catalog, PhraseType type,
                  const std::vector<int>& except = {}) {
  for (int c = 0; c < catalog.size(); ++c) {
    if (!is_type(catalog[c], type)) continue;
    if (std::find(except.begin(), except.end(), c) != except.end()) continue;
    for (int64_t f = 0; f < frames; ++f) {
      ASSERT_EQ(r.cls(f, c), 0) << catalog[c].id() << " frame " << f;
      ASSERT_NEAR(r.ind(f, c), 0.0, kTol) << catalog[c].id() << " frame " << f;
    }
  }
}

TEST(ClosedForm, DefaultThresholds) {
  EXPECT_DOUBLE_EQ(kpe::default_threshold(Profile::paper), 1e-4);
  EXPECT_DOUBLE_EQ(kpe::default_threshold(Profile::official), 1e-3);
}

// Left wrist rising 1 cm per frame from an outstretched arm.
TEST(ClosedForm, JointRisingAtConstantSpeed) {
  const int T = 20;
  const double v = 0.01;
  const auto poses = motion(T, [&](int i) {
    Pose p = base_pose();
    p[Joint::left_wrist][2] += v * i;
    return p;
  });
  const auto batch = batch_of({poses});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    const int ud = column(catalog, "pp:left_wrist:ud");
    for (int f = 0; f < T; ++f) {
      EXPECT_EQ(r.cls(f, ud), 1) << f;
      EXPECT_NEAR(r.ind(f, ud), v, kTol) << f;
    }
    expect_quiet(r, T, catalog, PhraseType::pp, {ud});
    expect_quiet(r, T, catalog, PhraseType::gvp);
    // The straight left arm bends: angle = pi - atan(dz / 0.25). The
    // official angle is the release's float32 arccos, which near pi (a
    // cosine ~ -1) is good to ~1e-6 only.
    const int arm = column(catalog, "lap:left_arm");
    const double arm_tol = profile == Profile::official ? 1e-5 : kTol;
    for (int f = 0; f < T; ++f) {
      const int i = std::max(f, 1);
      const double s = -(std::atan(v * i / 0.25) - std::atan(v * (i - 1) / 0.25));
      EXPECT_EQ(r.cls(f, arm), -1) << f;
      EXPECT_NEAR(r.ind(f, arm), s, arm_tol) << f;
    }
    expect_quiet(r, T, catalog, PhraseType::lap, {arm});
    // Distances to joints well below the wrist grow; the official
    // projection on normalize(1,1,1) changes by +-v/sqrt(3).
    for (int c = 0; c < catalog.size(); ++c) {
      const Phrase& p = catalog[c];
      if (p.type != PhraseType::pdp) continue;
      const bool involved = p.a == Joint::left_wrist || p.b == Joint::left_wrist;
      if (!involved) {
        for (int f = 0; f < T; ++f) {
          ASSERT_EQ(r.cls(f, c), 0) << p.id();
          ASSERT_EQ(r.ind(f, c), 0.0f) << p.id();
        }
        continue;
      }
      const Joint other = p.a == Joint::left_wrist ? p.b : p.a;
      const int sign = p.a == Joint::left_wrist ? 1 : -1;
      if (profile == Profile::official) {
        for (int f = 0; f < T; ++f) {
          EXPECT_EQ(r.cls(f, c), sign) << p.id() << " " << f;
          EXPECT_NEAR(r.ind(f, c), sign * v * kInvSqrt3, kTol) << p.id() << " " << f;
        }
      } else if (base_pose()[other][2] <= 1.0) {
        for (int f = 0; f < T; ++f) EXPECT_EQ(r.cls(f, c), 1) << p.id() << " " << f;
      }
    }
  }
}

// The base pose standing still: nothing moves, and each relative position is
// the coordinate difference along x (right), y (forward) or z (up).
void check_static(const std::vector<Pose>& poses, const Pose& geometry, double tol) {
  const auto batch = batch_of({poses});
  const int T = static_cast<int>(poses.size());
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const double threshold = kpe::default_threshold(profile);
    const KpResult r = run_cpu(batch, profile);
    for (PhraseType t : {PhraseType::pp, PhraseType::pdp, PhraseType::lap, PhraseType::gvp})
      expect_quiet(r, T, catalog, t);
    int positive = 0, negative = 0, zero = 0;
    for (int c = 0; c < catalog.size(); ++c) {
      const Phrase& p = catalog[c];
      if (p.type != PhraseType::prpp && p.type != PhraseType::lop) continue;
      const double s = geometry[p.a][static_cast<int>(p.axis)] - geometry[p.b][static_cast<int>(p.axis)];
      const int expected = kpe_test::class_of(s, threshold);
      positive += expected > 0;
      negative += expected < 0;
      zero += expected == 0;
      for (int f = 0; f < T; ++f) {
        ASSERT_EQ(r.cls(f, c), expected) << p.id() << " frame " << f;
        ASSERT_NEAR(r.ind(f, c), s, tol) << p.id() << " frame " << f;
      }
    }
    EXPECT_GT(positive, 50);
    EXPECT_GT(negative, 50);
    EXPECT_GT(zero, 5);
    // Hand spot checks of the geometry.
    EXPECT_EQ(r.cls(0, column(catalog, "prpp:left_wrist:right_wrist:rl")), -1);  // at the left of
    EXPECT_EQ(r.cls(0, column(catalog, "prpp:left_wrist:right_wrist:fb")), 0);
    EXPECT_EQ(r.cls(0, column(catalog, "prpp:left_wrist:right_wrist:ud")), 1);   // 1.45 vs 1.44
    EXPECT_EQ(r.cls(0, column(catalog, "lop:neck:pelvis:fb")), -1);              // neck behind
    EXPECT_EQ(r.cls(0, column(catalog, "prpp:neck:pelvis:ud")), 1);
    EXPECT_EQ(r.cls(0, column(catalog, "prpp:left_eye:right_eye:ud")), -1);     // 1.70 vs 1.71
    EXPECT_EQ(r.cls(0, column(catalog, "prpp:left_eye:right_eye:fb")), 0);
    EXPECT_EQ(r.cls(0, column(catalog, "prpp:left_foot:left_eye:fb")), -1);     // 0.10 vs 0.12
  }
}

TEST(ClosedForm, StaticPose) {
  const Pose p = base_pose();
  check_static(motion(5, [&](int) { return p; }), p, kTol);
}

TEST(ClosedForm, StaticPoseAnyYawAndPlace) {
  for (double yaw : {0.7, std::numbers::pi / 2, -2.3, std::numbers::pi}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw));
    const Pose p = kpe_test::yawed(base_pose(), yaw, {0.3, -0.2, 0.0});
    check_static(motion(4, [&](int) { return p; }), base_pose(), kTol);
  }
}

// The left elbow bends from 2.9 rad to 1.7 rad at 0.03 rad per frame, then
// unbends back: LAP left arm is -1 then +1 with indicator -+0.03.
TEST(ClosedForm, ElbowBendsThenUnbends) {
  const int T = 81;
  auto theta = [](int i) { return i <= 40 ? 2.9 - 0.03 * i : 1.7 + 0.03 * (i - 40); };
  const auto poses = motion(T, [&](int i) {
    Pose p = base_pose();
    const Vec elbow = p[Joint::left_elbow];
    // shoulder - elbow points along +x; the wrist leaves the elbow at angle
    // theta from it in the x-z plane.
    p[Joint::left_wrist] = elbow + 0.25 * Vec{std::cos(theta(i)), 0.0, std::sin(theta(i))};
    return p;
  });
  const auto batch = batch_of({poses});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    const int arm = column(catalog, "lap:left_arm");
    for (int f = 0; f < T; ++f) {
      const int expected = f <= 40 ? -1 : 1;
      EXPECT_EQ(r.cls(f, arm), expected) << f;
      EXPECT_NEAR(r.ind(f, arm), 0.03 * expected, kTol) << f;
    }
    EXPECT_EQ(catalog[arm].text(r.cls(0, arm)), "left arm bends");
    EXPECT_EQ(catalog[arm].text(r.cls(T - 1, arm)), "left arm unbends");
    expect_quiet(r, T, catalog, PhraseType::lap, {arm});
    expect_quiet(r, T, catalog, PhraseType::gvp);
  }
}

// The whole body translating along one of its own axes, at any yaw.
struct Travel {
  const char* axis;  // "rl", "fb", "ud"
  int sign;
};

void check_travel(double yaw, Travel travel) {
  const double speed = 0.02;
  const Vec right{std::cos(yaw), std::sin(yaw), 0.0};
  const Vec forward{-std::sin(yaw), std::cos(yaw), 0.0};
  const Vec up{0.0, 0.0, 1.0};
  const std::string axis = travel.axis;
  const Vec dir = axis == "rl" ? right : axis == "fb" ? forward : up;
  const int T = 30;
  const auto poses = motion(T, [&](int i) {
    return kpe_test::yawed(base_pose(), yaw, (speed * travel.sign * i) * dir);
  });
  const auto batch = batch_of({poses});
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile) + " yaw " + std::to_string(yaw) + " " + axis + " " +
                 std::to_string(travel.sign));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    for (const char* a : {"rl", "fb", "ud"}) {
      const int c = column(catalog, std::string("gvp:") + a);
      const bool moving = axis == a;
      for (int f = 0; f < T; ++f) {
        ASSERT_EQ(r.cls(f, c), moving ? travel.sign : 0) << a << " frame " << f;
        ASSERT_NEAR(r.ind(f, c), moving ? speed * travel.sign : 0.0, kTol) << a << " frame " << f;
      }
    }
    // The released GVP layout: paper rl, fb, ud; official ud, rl, fb.
    const int fixed_column = profile == Profile::paper
                                 ? (axis == "rl" ? 389 : axis == "fb" ? 390 : 391)
                                 : (axis == "ud" ? 389 : axis == "rl" ? 390 : 391);
    EXPECT_EQ(r.cls(T / 2, fixed_column), travel.sign);
    for (PhraseType t : {PhraseType::pp, PhraseType::pdp, PhraseType::lap}) {
      for (int c = 0; c < catalog.size(); ++c) {
        if (catalog[c].type != t) continue;
        for (int f = 0; f < T; ++f) ASSERT_EQ(r.cls(f, c), 0) << catalog[c].id() << " " << f;
      }
    }
  }
}

TEST(ClosedForm, PelvisMovesAlongFacingDirection) {
  for (double yaw : {0.0, 0.5, std::numbers::pi / 2, 2.0, std::numbers::pi, -2.5})
    check_travel(yaw, {"fb", +1});
}

TEST(ClosedForm, PelvisMovesBackwardsSidewaysAndVertically) {
  for (double yaw : {0.0, 1.1, -0.4}) {
    check_travel(yaw, {"fb", -1});
    check_travel(yaw, {"rl", +1});
    check_travel(yaw, {"rl", -1});
    check_travel(yaw, {"ud", +1});
    check_travel(yaw, {"ud", -1});
  }
}

// The wrists approach each other along x for 30 frames, then separate.
TEST(ClosedForm, PairApproachesThenSeparates) {
  const int T = 61;
  auto gap = [](int i) { return i <= 30 ? 1.4 - 0.01 * i : 1.1 + 0.01 * (i - 30); };  // rw.x - lw.x
  const auto poses = motion(T, [&](int i) {
    Pose p = base_pose();
    p[Joint::left_wrist][0] = -gap(i) / 2;
    p[Joint::right_wrist][0] = gap(i) / 2;
    return p;
  });
  const auto batch = batch_of({poses});
  // |lw - rw| with a 0.01 z offset (1.45 vs 1.44).
  auto dist = [&](int i) { return std::hypot(gap(i), 0.01); };
  for (Profile profile : kProfiles) {
    SCOPED_TRACE(pname(profile));
    const Catalog& catalog = Catalog::get(profile);
    const KpResult r = run_cpu(batch, profile);
    const int c = column(catalog, "pdp:left_wrist:right_wrist");
    for (int f = 0; f < T; ++f) {
      const int i = std::max(f, 1);
      if (profile == Profile::paper) {
        // Distance shrinks then grows.
        EXPECT_EQ(r.cls(f, c), f <= 30 ? -1 : 1) << f;
        EXPECT_NEAR(r.ind(f, c), dist(i) - dist(i - 1), kTol) << f;
      } else {
        // <lw - rw, n> = -gap / sqrt(3) + const: grows then shrinks.
        EXPECT_EQ(r.cls(f, c), f <= 30 ? 1 : -1) << f;
        EXPECT_NEAR(r.ind(f, c), -(gap(i) - gap(i - 1)) * kInvSqrt3, kTol) << f;
      }
    }
    EXPECT_EQ(catalog[c].text(-1), "left wrist moves towards right wrist");
    // Pairs that do not involve a wrist stay still.
    for (int k = 0; k < catalog.size(); ++k) {
      const Phrase& p = catalog[k];
      if (p.type != PhraseType::pdp) continue;
      if (p.a == Joint::left_wrist || p.a == Joint::right_wrist || p.b == Joint::left_wrist ||
          p.b == Joint::right_wrist)
        continue;
      for (int f = 0; f < T; ++f) ASSERT_EQ(r.cls(f, k), 0) << p.id();
    }
  }
}

// A walk and the same walk turned about z and moved: identical KP (the
// official PDP projects on a fixed world diagonal, so it is not invariant
// and is left out there).
TEST(ClosedForm, YawInvariance) {
  const int64_t T = 150;
  const std::vector<float> walk = kpe::synthetic_walk(T, 42);
  for (double yaw : {0.3, std::numbers::pi / 2, -2.0, std::numbers::pi}) {
    std::vector<float> turned(walk.size());
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (size_t p = 0; p < walk.size(); p += 3) {
      const double x = walk[p], y = walk[p + 1], z = walk[p + 2];
      turned[p] = static_cast<float>(c * x - s * y + 0.4);
      turned[p + 1] = static_cast<float>(s * x + c * y - 0.7);
      turned[p + 2] = static_cast<float>(z);
    }
    kpe::MotionBatch a, b;
    a.append("walk", walk);
    b.append("turned", turned);
    for (Profile profile : kProfiles) {
      SCOPED_TRACE(pname(profile) + " yaw " + std::to_string(yaw));
      const Catalog& catalog = Catalog::get(profile);
      const double threshold = kpe::default_threshold(profile);
      const KpResult ra = run_cpu(a, profile), rb = run_cpu(b, profile);
      int64_t compared = 0, nonzero = 0;
      for (int64_t f = 0; f < T; ++f)
        for (int k = 0; k < kNumPhrases; ++k) {
          if (profile == Profile::official && catalog[k].type == PhraseType::pdp) continue;
          const double va = ra.ind(f, k), vb = rb.ind(f, k);
          ASSERT_NEAR(va, vb, 2e-5) << catalog[k].id() << " frame " << f;
          if (std::fabs(std::fabs(va) - threshold) < 1e-5) continue;
          ++compared;
          nonzero += ra.cls(f, k) != 0;
          ASSERT_EQ(ra.cls(f, k), rb.cls(f, k)) << catalog[k].id() << " frame " << f;
        }
      EXPECT_GT(compared, T * 300);
      EXPECT_GT(nonzero, T * 100);
    }
  }
}

// Frame 0 of the differenced types takes frame 1's value; the last GVP frame
// takes the one before.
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
