// The phrase catalog: size, column layout, identifiers, text forms, the
// official GVP order, and which phrases each skeleton can evaluate. Rows are
// checked against the released catalog-392.tsv and kpg.txt when the reference
// folder exists (skipped otherwise), and against hand-pinned columns always.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/kp/catalog.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/joints.h"
#include "engine/motion/skeleton.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Axis;
using kpe::Catalog;
using kpe::Joint;
using kpe::Limb;
using kpe::Phrase;
using kpe::PhraseType;
using kpe::Profile;
using kpe_test::kProfiles;
using kpe_test::reference_dir;

// The 26 columns of catalog-392.tsv that read an eye (all prpp).
const std::vector<int> kEyeColumns = {216, 217, 218, 219, 247, 248, 249, 250, 276,
                                      277, 278, 279, 302, 303, 304, 305, 354, 355,
                                      356, 357, 363, 364, 365, 366, 379, 380};

std::vector<std::string> split(const std::string& s, const std::string& sep) {
  std::vector<std::string> parts;
  size_t from = 0;
  for (size_t at; (at = s.find(sep, from)) != std::string::npos; from = at + sep.size())
    parts.push_back(s.substr(from, at - from));
  parts.push_back(s.substr(from));
  return parts;
}

bool is_dynamic(PhraseType t) {
  return t == PhraseType::pp || t == PhraseType::pdp || t == PhraseType::lap ||
         t == PhraseType::gvp;
}

bool same_definition(const Phrase& p, const Phrase& q) {
  return p.type == q.type && p.a == q.a && p.b == q.b && p.axis == q.axis && p.limb == q.limb;
}

TEST(Catalog, SizeAndTypeCounts) {
  EXPECT_EQ(kpe::kNumPhrases, 392);
  for (Profile profile : kProfiles) {
    const Catalog& catalog = Catalog::get(profile);
    EXPECT_EQ(catalog.size(), 392);
    EXPECT_EQ(static_cast<int>(catalog.phrases().size()), 392);
    EXPECT_EQ(catalog.profile(), profile);
    const auto counts = catalog.type_counts();
    EXPECT_EQ(counts[static_cast<int>(PhraseType::pp)], 34);
    EXPECT_EQ(counts[static_cast<int>(PhraseType::pdp)], 81);
    EXPECT_EQ(counts[static_cast<int>(PhraseType::prpp)], 242);
    EXPECT_EQ(counts[static_cast<int>(PhraseType::lop)], 24);
    EXPECT_EQ(counts[static_cast<int>(PhraseType::lap)], 8);
    EXPECT_EQ(counts[static_cast<int>(PhraseType::gvp)], 3);
    // Counting by hand agrees with type_counts.
    int lap = 0;
    for (const Phrase& p : catalog.phrases()) lap += p.type == PhraseType::lap;
    EXPECT_EQ(lap, 8);
  }
}

TEST(Catalog, TypeBlocksAreContiguous) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  for (int c = 0; c < 392; ++c) {
    const PhraseType t = catalog[c].type;
    if (c < 34) EXPECT_EQ(t, PhraseType::pp) << c;
    else if (c < 115) EXPECT_EQ(t, PhraseType::pdp) << c;
    else if (c < 381) EXPECT_TRUE(t == PhraseType::prpp || t == PhraseType::lop) << c;
    else if (c < 389) EXPECT_EQ(t, PhraseType::lap) << c;
    else EXPECT_EQ(t, PhraseType::gvp) << c;
  }
}

// Columns pinned by hand from the released catalog, so the layout is checked
// even without the reference folder.
TEST(Catalog, PinnedColumns) {
  const Catalog& c = Catalog::get(Profile::paper);
  auto expect = [&](int col, PhraseType t, Joint a, Joint b, Axis axis) {
    SCOPED_TRACE("column " + std::to_string(col));
    EXPECT_EQ(c[col].type, t);
    EXPECT_EQ(c[col].a, a);
    EXPECT_EQ(c[col].b, b);
    EXPECT_EQ(c[col].axis, axis);
  };
  expect(0, PhraseType::pp, Joint::left_wrist, Joint::none, Axis::right);
  expect(1, PhraseType::pp, Joint::left_wrist, Joint::none, Axis::forward);
  expect(2, PhraseType::pp, Joint::left_wrist, Joint::none, Axis::up);
  expect(18, PhraseType::pp, Joint::left_shoulder, Joint::none, Axis::forward);
  expect(21, PhraseType::pp, Joint::right_shoulder, Joint::none, Axis::up);
  expect(33, PhraseType::pp, Joint::neck, Joint::none, Axis::up);
  EXPECT_EQ(c[34].type, PhraseType::pdp);
  EXPECT_EQ(c[34].a, Joint::left_wrist);
  EXPECT_EQ(c[34].b, Joint::right_wrist);
  EXPECT_EQ(c[106].a, Joint::left_foot);
  EXPECT_EQ(c[106].b, Joint::right_foot);
  EXPECT_EQ(c[114].a, Joint::right_foot);
  EXPECT_EQ(c[114].b, Joint::pelvis);
  expect(115, PhraseType::prpp, Joint::left_wrist, Joint::right_wrist, Axis::right);
  expect(117, PhraseType::prpp, Joint::left_wrist, Joint::right_wrist, Axis::up);
  expect(118, PhraseType::lop, Joint::left_wrist, Joint::left_elbow, Axis::right);
  expect(120, PhraseType::lop, Joint::left_wrist, Joint::left_elbow, Axis::up);
  expect(121, PhraseType::prpp, Joint::left_wrist, Joint::right_elbow, Axis::right);
  expect(216, PhraseType::prpp, Joint::left_elbow, Joint::left_eye, Axis::right);
  expect(362, PhraseType::prpp, Joint::right_foot, Joint::pelvis, Axis::up);
  expect(371, PhraseType::lop, Joint::neck, Joint::pelvis, Axis::forward);
  expect(372, PhraseType::prpp, Joint::neck, Joint::pelvis, Axis::up);
  expect(380, PhraseType::prpp, Joint::left_eye, Joint::right_eye, Axis::up);
  const Limb limbs[] = {Limb::left_arm,  Limb::left_leg,  Limb::left_upper_arm,
                        Limb::left_thigh, Limb::right_arm, Limb::right_leg,
                        Limb::right_upper_arm, Limb::right_thigh};
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(c[381 + k].type, PhraseType::lap);
    EXPECT_EQ(c[381 + k].limb, limbs[k]) << 381 + k;
  }
  expect(389, PhraseType::gvp, Joint::none, Joint::none, Axis::right);
  expect(390, PhraseType::gvp, Joint::none, Joint::none, Axis::forward);
  expect(391, PhraseType::gvp, Joint::none, Joint::none, Axis::up);
}

// Every row of the paper catalog against catalog-392.tsv; the official
// catalog against the same rows with its GVP columns holding ud, rl, fb.
TEST(Catalog, MatchesReferenceTsv) {
  const auto path = reference_dir() / "catalog-392.tsv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const auto lines = kpe_test::read_lines(path);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "index\ttype\targuments");
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 1; i < lines.size(); ++i)
    if (!lines[i].empty()) rows.push_back(split(lines[i], "\t"));
  ASSERT_EQ(rows.size(), 392u);

  for (Profile profile : kProfiles) {
    const Catalog& catalog = Catalog::get(profile);
    for (int c = 0; c < 392; ++c) {
      SCOPED_TRACE(std::string(kpe::profile_id(profile)) + " column " + std::to_string(c) +
                   ": " + lines[c + 1]);
      const auto& row = rows[c];
      ASSERT_EQ(row.size(), 3u);
      EXPECT_EQ(row[0], std::to_string(c));
      const Phrase& p = catalog[c];
      EXPECT_EQ(kpe::type_id(p.type), row[1]);
      const auto args = split(row[2], ", ");
      switch (p.type) {
        case PhraseType::pp:
          ASSERT_EQ(args.size(), 2u);
          EXPECT_EQ(kpe::joint_text(p.a), args[0]);
          EXPECT_EQ(kpe::axis_id(p.axis), args[1]);
          EXPECT_EQ(p.b, Joint::none);
          break;
        case PhraseType::pdp:
          ASSERT_EQ(args.size(), 2u);
          EXPECT_EQ(kpe::joint_text(p.a), args[0]);
          EXPECT_EQ(kpe::joint_text(p.b), args[1]);
          break;
        case PhraseType::prpp:
        case PhraseType::lop:
          ASSERT_EQ(args.size(), 3u);
          EXPECT_EQ(kpe::joint_text(p.a), args[0]);
          EXPECT_EQ(kpe::joint_text(p.b), args[1]);
          EXPECT_EQ(kpe::axis_id(p.axis), args[2]);
          break;
        case PhraseType::lap:
          ASSERT_EQ(args.size(), 1u);
          EXPECT_EQ(kpe::limb_text(p.limb), args[0]);
          break;
        case PhraseType::gvp: {
          ASSERT_EQ(args.size(), 1u);
          // The released code fills rl, fb, ud labelled columns with ud, rl, fb.
          const char* official[] = {"ud", "rl", "fb"};
          const std::string expected =
              profile == Profile::paper ? args[0] : std::string(official[c - 389]);
          EXPECT_EQ(kpe::axis_id(p.axis), expected);
          break;
        }
      }
    }
  }
}

// The per-type lists of KP/*.txt hold the catalog's rows of each type.
TEST(Catalog, MatchesReferencePerTypeLists) {
  const auto dir = reference_dir() / "KP";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir;
  const Catalog& catalog = Catalog::get(Profile::paper);
  int lists = 0;  // the release ships some of the five lists (lap and lop here)
  for (const char* type : {"pp", "pdp", "prpp", "lop", "lap"}) {
    const auto path = dir / (std::string(type) + ".txt");
    if (!std::filesystem::exists(path)) continue;
    ++lists;
    std::vector<std::string> listed;
    for (const auto& l : kpe_test::read_lines(path))
      if (!l.empty()) listed.push_back(l);
    std::vector<std::string> ours;
    for (const Phrase& p : catalog.phrases()) {
      if (kpe::type_id(p.type) != type) continue;
      switch (p.type) {
        case PhraseType::pp:
          ours.push_back(std::string(kpe::joint_text(p.a)) + ", " + std::string(kpe::axis_id(p.axis)));
          break;
        case PhraseType::pdp:
          ours.push_back(std::string(kpe::joint_text(p.a)) + ", " + std::string(kpe::joint_text(p.b)));
          break;
        case PhraseType::lap: ours.emplace_back(kpe::limb_text(p.limb)); break;
        default:
          ours.push_back(std::string(kpe::joint_text(p.a)) + ", " +
                         std::string(kpe::joint_text(p.b)) + ", " +
                         std::string(kpe::axis_id(p.axis)));
      }
    }
    // The released per-type files hold the same phrases, not always in
    // column order (prpp is listed in another order).
    std::sort(ours.begin(), ours.end());
    std::sort(listed.begin(), listed.end());
    EXPECT_EQ(ours, listed) << type;
  }
  EXPECT_GT(lists, 0) << "no per-type list in " << dir;
}

TEST(Catalog, IdsUniqueAndWellFormed) {
  for (Profile profile : kProfiles) {
    const Catalog& catalog = Catalog::get(profile);
    std::set<std::string> ids;
    for (const Phrase& p : catalog.phrases()) EXPECT_TRUE(ids.insert(p.id()).second) << p.id();
    EXPECT_EQ(ids.size(), 392u);
  }
  const Catalog& c = Catalog::get(Profile::paper);
  EXPECT_EQ(c[0].id(), "pp:left_wrist:rl");
  EXPECT_EQ(c[2].id(), "pp:left_wrist:ud");
  EXPECT_EQ(c[34].id(), "pdp:left_wrist:right_wrist");
  EXPECT_EQ(c[115].id(), "prpp:left_wrist:right_wrist:rl");
  EXPECT_EQ(c[119].id(), "lop:left_wrist:left_elbow:fb");
  EXPECT_EQ(c[383].id(), "lap:left_upper_arm");
  EXPECT_EQ(c[389].id(), "gvp:rl");
  EXPECT_EQ(c[391].id(), "gvp:ud");
  const Catalog& o = Catalog::get(Profile::official);
  EXPECT_EQ(o[389].id(), "gvp:ud");
  EXPECT_EQ(o[390].id(), "gvp:rl");
  EXPECT_EQ(o[391].id(), "gvp:fb");
}

TEST(Catalog, OfficialDiffersOnlyInGvpOrder) {
  const Catalog& paper = Catalog::get(Profile::paper);
  const Catalog& official = Catalog::get(Profile::official);
  for (int c = 0; c < 389; ++c)
    EXPECT_TRUE(same_definition(paper[c], official[c])) << "column " << c;
  const Axis expected[] = {Axis::up, Axis::right, Axis::forward};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(official[389 + k].type, PhraseType::gvp);
    EXPECT_EQ(official[389 + k].axis, expected[k]) << 389 + k;
  }
}

TEST(Catalog, ProfilesAndThresholds) {
  EXPECT_EQ(kpe::profile_from_id("paper"), Profile::paper);
  EXPECT_EQ(kpe::profile_from_id("official"), Profile::official);
  EXPECT_EQ(kpe::profile_id(Profile::paper), "paper");
  EXPECT_EQ(kpe::profile_id(Profile::official), "official");
  EXPECT_THROW(kpe::profile_from_id("released"), kpe::Error);
  EXPECT_THROW(kpe::profile_from_id(""), kpe::Error);
  EXPECT_DOUBLE_EQ(kpe::default_threshold(Profile::paper), 1e-4);
  EXPECT_DOUBLE_EQ(kpe::default_threshold(Profile::official), 1e-3);
}

TEST(Catalog, IdentifierHelpers) {
  EXPECT_EQ(kpe::axis_id(Axis::right), "rl");
  EXPECT_EQ(kpe::axis_id(Axis::forward), "fb");
  EXPECT_EQ(kpe::axis_id(Axis::up), "ud");
  EXPECT_EQ(kpe::joint_text(Joint::left_wrist), "left wrist");
  EXPECT_EQ(kpe::joint_id(Joint::right_shoulder), "right_shoulder");
  // kp17 order as specified.
  const char* order[] = {"pelvis", "left hip", "right hip", "left knee", "right knee",
                         "left foot", "right foot", "neck", "left shoulder", "right shoulder",
                         "head", "left elbow", "right elbow", "left wrist", "right wrist",
                         "left eye", "right eye"};
  for (int j = 0; j < kpe::kNumJoints; ++j) EXPECT_EQ(kpe::joint_text(static_cast<Joint>(j)), order[j]);
}

// Limb vectors as specified: "a-b" means x_a - x_b.
TEST(Catalog, LimbVectorsMatchSpec) {
  struct Expected {
    Limb limb;
    const char* text;
    Joint h1, t1, h2, t2;
  };
  const Expected table[] = {
      {Limb::left_arm, "left arm", Joint::left_wrist, Joint::left_elbow, Joint::left_shoulder, Joint::left_elbow},
      {Limb::left_leg, "left leg", Joint::left_foot, Joint::left_knee, Joint::left_hip, Joint::left_knee},
      {Limb::left_upper_arm, "left upper arm", Joint::left_shoulder, Joint::left_hip, Joint::left_shoulder, Joint::left_elbow},
      {Limb::left_thigh, "left thigh", Joint::pelvis, Joint::neck, Joint::left_hip, Joint::left_knee},
      {Limb::right_arm, "right arm", Joint::right_wrist, Joint::right_elbow, Joint::right_shoulder, Joint::right_elbow},
      {Limb::right_leg, "right leg", Joint::right_foot, Joint::right_knee, Joint::right_hip, Joint::right_knee},
      {Limb::right_upper_arm, "right upper arm", Joint::right_shoulder, Joint::right_hip, Joint::right_shoulder, Joint::right_elbow},
      {Limb::right_thigh, "right thigh", Joint::pelvis, Joint::neck, Joint::right_hip, Joint::right_knee},
  };
  for (const Expected& e : table) {
    SCOPED_TRACE(e.text);
    EXPECT_EQ(kpe::limb_text(e.limb), e.text);
    const kpe::LimbVectors v = kpe::limb_vectors(e.limb);
    EXPECT_EQ(v.v1_head, e.h1);
    EXPECT_EQ(v.v1_tail, e.t1);
    EXPECT_EQ(v.v2_head, e.h2);
    EXPECT_EQ(v.v2_tail, e.t2);
  }
}

TEST(Catalog, TextFormsByHand) {
  const Catalog& c = Catalog::get(Profile::paper);
  EXPECT_EQ(c[2].text(+1), "left wrist moves upwards");
  EXPECT_EQ(c[2].text(-1), "left wrist moves downwards");
  EXPECT_EQ(c[0].text(+1), "left wrist moves rightwards");
  EXPECT_EQ(c[0].text(-1), "left wrist moves leftwards");
  EXPECT_EQ(c[1].text(+1), "left wrist moves forwards");
  EXPECT_EQ(c[1].text(-1), "left wrist moves backwards");
  EXPECT_EQ(c[34].text(+1), "left wrist moves away from right wrist");
  EXPECT_EQ(c[34].text(-1), "left wrist moves towards right wrist");
  EXPECT_EQ(c[115].text(+1), "left wrist is at the right of right wrist");
  EXPECT_EQ(c[115].text(-1), "left wrist is at the left of right wrist");
  EXPECT_EQ(c[116].text(+1), "left wrist is in front of right wrist");
  EXPECT_EQ(c[116].text(-1), "left wrist is behind right wrist");
  EXPECT_EQ(c[117].text(+1), "left wrist is above right wrist");
  EXPECT_EQ(c[117].text(-1), "left wrist is below right wrist");
  EXPECT_EQ(c[120].text(+1), "left wrist is above left elbow");
  EXPECT_EQ(c[381].text(+1), "left arm unbends");
  EXPECT_EQ(c[381].text(-1), "left arm bends");
  EXPECT_EQ(c[387].text(-1), "right upper arm bends");
  EXPECT_EQ(c[389].text(+1), "the person moves rightwards");
  EXPECT_EQ(c[389].text(-1), "the person moves leftwards");
  EXPECT_EQ(c[391].text(+1), "the person moves upwards");
  const Catalog& o = Catalog::get(Profile::official);
  EXPECT_EQ(o[389].text(+1), "the person moves upwards");
  EXPECT_EQ(o[391].text(-1), "the person moves backwards");
}

// Every dynamic phrase's two texts are KPG prompt lines; the first 252 lines
// of kpg.txt are exactly those texts in column order, +1 before -1.
TEST(Catalog, DynamicTextsAreKpgLines) {
  const auto path = reference_dir() / "kpg.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const auto lines = kpe_test::read_lines(path);
  const std::set<std::string> kpg(lines.begin(), lines.end());
  for (Profile profile : kProfiles) {
    const Catalog& catalog = Catalog::get(profile);
    int dynamic = 0;
    for (int c = 0; c < catalog.size(); ++c) {
      const Phrase& p = catalog[c];
      if (!is_dynamic(p.type)) continue;
      ++dynamic;
      for (int s : {+1, -1})
        EXPECT_TRUE(kpg.count(p.text(s))) << "column " << c << ": '" << p.text(s) << "'";
    }
    EXPECT_EQ(dynamic, 34 + 81 + 8 + 3);
  }
  const Catalog& paper = Catalog::get(Profile::paper);
  std::vector<std::string> expected;
  for (const Phrase& p : paper.phrases())
    if (is_dynamic(p.type)) {
      expected.push_back(p.text(+1));
      expected.push_back(p.text(-1));
    }
  ASSERT_GE(lines.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(lines[k], expected[k]) << "line " << k + 1;
}

// "X is REL Y, then REL2 Y": the first part is a prpp/lop text, the second
// the text of the opposite sign without its subject.
TEST(Catalog, StaticTextsMatchKpgSignChanges) {
  const auto path = reference_dir() / "kpg.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const Catalog& catalog = Catalog::get(Profile::paper);
  std::multimap<std::string, std::pair<int, int>> by_text;  // text -> (column, sign)
  for (int c = 0; c < catalog.size(); ++c) {
    const Phrase& p = catalog[c];
    if (p.type != PhraseType::prpp && p.type != PhraseType::lop) continue;
    for (int s : {+1, -1}) by_text.insert({p.text(s), {c, s}});
  }
  std::set<std::pair<int, int>> covered;
  int sign_change_lines = 0;
  for (const std::string& line : kpe_test::read_lines(path)) {
    const size_t then = line.find(", then ");
    if (then == std::string::npos) continue;
    ++sign_change_lines;
    const std::string first = line.substr(0, then);
    const std::string second = line.substr(then + 7);
    const auto range = by_text.equal_range(first);
    ASSERT_NE(range.first, range.second) << "no prpp/lop text for '" << first << "' in: " << line;
    bool matched = false;
    for (auto it = range.first; it != range.second; ++it) {
      const auto [c, s] = it->second;
      const std::string subject = std::string(kpe::joint_text(catalog[c].a)) + " is ";
      ASSERT_EQ(first.rfind(subject, 0), 0u) << line;
      if (catalog[c].text(-s) == subject + second) {
        matched = true;
        covered.insert({c, s});
      }
    }
    EXPECT_TRUE(matched) << "second half does not match the opposite sign: " << line;
  }
  EXPECT_EQ(sign_change_lines, 2 * (242 + 24));
  EXPECT_EQ(covered.size(), static_cast<size_t>(2 * (242 + 24)));
}

TEST(Catalog, PhraseJointsReadByEachType) {
  const Catalog& c = Catalog::get(Profile::paper);
  auto has = [](const Phrase& p, Joint j) {
    const auto v = p.joints();
    return std::find(v.begin(), v.end(), j) != v.end();
  };
  for (const Phrase& p : c.phrases()) {
    const auto joints = p.joints();
    std::set<Joint> unique(joints.begin(), joints.end());
    EXPECT_EQ(unique.size(), joints.size()) << p.id();
    EXPECT_FALSE(has(p, Joint::none)) << p.id();
    switch (p.type) {
      case PhraseType::pp:
        EXPECT_TRUE(has(p, p.a) && has(p, Joint::pelvis) && has(p, Joint::left_hip) &&
                    has(p, Joint::right_hip)) << p.id();
        break;
      case PhraseType::pdp: EXPECT_TRUE(has(p, p.a) && has(p, p.b)) << p.id(); break;
      case PhraseType::prpp:
      case PhraseType::lop:
        EXPECT_TRUE(has(p, p.a) && has(p, p.b) && has(p, Joint::left_hip) &&
                    has(p, Joint::right_hip)) << p.id();
        break;
      case PhraseType::lap: {
        const auto v = kpe::limb_vectors(p.limb);
        EXPECT_TRUE(has(p, v.v1_head) && has(p, v.v1_tail) && has(p, v.v2_head) && has(p, v.v2_tail));
        break;
      }
      case PhraseType::gvp:
        EXPECT_TRUE(has(p, Joint::pelvis) && has(p, Joint::left_hip) && has(p, Joint::right_hip));
        break;
    }
  }
}

TEST(Catalog, AvailabilityPerSkeleton) {
  for (Profile profile : kProfiles) {
    const Catalog& catalog = Catalog::get(profile);
    std::vector<int> eye_columns;
    for (int c = 0; c < catalog.size(); ++c) {
      const Phrase& p = catalog[c];
      if (p.a == Joint::left_eye || p.a == Joint::right_eye || p.b == Joint::left_eye ||
          p.b == Joint::right_eye)
        eye_columns.push_back(c);
    }
    EXPECT_EQ(eye_columns, kEyeColumns);
    for (const char* name : {"kp17", "smplx"}) {
      const auto available = kpe::phrase_availability(kpe::skeleton_by_name(name), catalog);
      ASSERT_EQ(available.size(), 392u);
      EXPECT_EQ(std::count(available.begin(), available.end(), 1), 392) << name;
    }
    for (const char* name : {"smpl", "humanml3d"}) {
      const auto available = kpe::phrase_availability(kpe::skeleton_by_name(name), catalog);
      ASSERT_EQ(available.size(), 392u);
      EXPECT_EQ(std::count(available.begin(), available.end(), 0), 26) << name;
      for (int c = 0; c < 392; ++c) {
        const bool eye = std::binary_search(kEyeColumns.begin(), kEyeColumns.end(), c);
        EXPECT_EQ(available[c], eye ? 0 : 1) << name << " column " << c;
      }
    }
  }
}

TEST(Catalog, EyeColumnsMatchReferenceTsv) {
  const auto path = reference_dir() / "catalog-392.tsv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  std::vector<int> eye;
  const auto lines = kpe_test::read_lines(path);
  for (size_t i = 1; i < lines.size(); ++i)
    if (lines[i].find("eye") != std::string::npos) eye.push_back(std::stoi(lines[i]));
  EXPECT_EQ(eye, kEyeColumns);
}

}  // namespace
