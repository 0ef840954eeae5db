// Extraction on motions whose Kinematic Phrases are known in closed form:
// every expected class and indicator here is computed by hand from the
// motion's definition, for both profiles (the rules of whole sequences and
// batches: test_extract_sequence_rules.cpp).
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

}  // namespace
