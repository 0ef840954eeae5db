// What the closed-form extraction tests share (test_extract_closed_form.cpp,
// test_extract_sequence_rules.cpp): their names, a motion from a pose per
// frame, and the check that a phrase type stays quiet.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/kp/extract.h"
#include "tests/support/engine_test_support.h"

namespace kpe_test::closed_form {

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

inline constexpr double kTol = 1e-6;  // indicator vs closed form
inline const double kInvSqrt3 = 1.0 / std::sqrt(3.0);

inline std::vector<Pose> motion(int frames, const std::function<Pose(int)>& at) {
  std::vector<Pose> out;
  for (int i = 0; i < frames; ++i) out.push_back(at(i));
  return out;
}

inline std::string pname(Profile p) { return std::string(kpe::profile_id(p)); }

inline bool is_type(const Phrase& p, PhraseType t) { return p.type == t; }

// Every column of `type` other than those in `except` is class 0 with a
// near-zero indicator on every frame.
inline void expect_quiet(const KpResult& r, int64_t frames, const Catalog& catalog, PhraseType type,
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

}  // namespace kpe_test::closed_form
