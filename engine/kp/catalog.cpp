#include "engine/kp/catalog.h"

#include <algorithm>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

constexpr unsigned kRight = 1, kForward = 2, kUp = 4;

struct CatalogRow {
  PhraseType type;
  Joint a, b;
  unsigned axes;
  Limb limb = Limb::left_arm;
};

constexpr CatalogRow kRows[] = {
#include "engine/kp/catalog_kp392.inc"
};

std::vector<Phrase> expand_rows() {
  std::vector<Phrase> out;
  for (const CatalogRow& row : kRows) {
    if (row.axes == 0) {
      out.push_back({row.type, row.a, row.b, Axis::right, row.limb});
      continue;
    }
    const Axis axes[] = {Axis::right, Axis::forward, Axis::up};
    for (int i = 0; i < 3; ++i)
      if (row.axes & (1u << i)) out.push_back({row.type, row.a, row.b, axes[i], row.limb});
  }
  return out;
}

// The released code fills its three GVP columns with ud, rl, fb.
std::vector<Phrase> official_order(std::vector<Phrase> phrases) {
  const Axis released[] = {Axis::up, Axis::right, Axis::forward};
  int k = 0;
  for (Phrase& p : phrases)
    if (p.type == PhraseType::gvp) p.axis = released[k++];
  return phrases;
}

constexpr std::string_view kLimbIds[] = {
    "left_arm", "left_leg", "left_upper_arm", "left_thigh",
    "right_arm", "right_leg", "right_upper_arm", "right_thigh"};
constexpr std::string_view kLimbTexts[] = {
    "left arm", "left leg", "left upper arm", "left thigh",
    "right arm", "right leg", "right upper arm", "right thigh"};

std::string axis_motion_word(Axis axis, int sign) {
  switch (axis) {
    case Axis::right: return sign > 0 ? "rightwards" : "leftwards";
    case Axis::forward: return sign > 0 ? "forwards" : "backwards";
    case Axis::up: return sign > 0 ? "upwards" : "downwards";
  }
  return {};
}

std::string axis_relation(Axis axis, int sign) {
  switch (axis) {
    case Axis::right: return sign > 0 ? "at the right of" : "at the left of";
    case Axis::forward: return sign > 0 ? "in front of" : "behind";
    case Axis::up: return sign > 0 ? "above" : "below";
  }
  return {};
}

}  // namespace

std::string_view type_id(PhraseType t) {
  constexpr std::string_view ids[] = {"pp", "pdp", "prpp", "lop", "lap", "gvp"};
  return ids[static_cast<int>(t)];
}

std::string_view axis_id(Axis a) {
  constexpr std::string_view ids[] = {"rl", "fb", "ud"};
  return ids[static_cast<int>(a)];
}

std::string_view limb_id(Limb l) { return kLimbIds[static_cast<int>(l)]; }
std::string_view limb_text(Limb l) { return kLimbTexts[static_cast<int>(l)]; }

LimbVectors limb_vectors(Limb l) {
  using J = Joint;
  switch (l) {
    case Limb::left_arm: return {J::left_wrist, J::left_elbow, J::left_shoulder, J::left_elbow};
    case Limb::left_leg: return {J::left_foot, J::left_knee, J::left_hip, J::left_knee};
    case Limb::left_upper_arm: return {J::left_shoulder, J::left_hip, J::left_shoulder, J::left_elbow};
    case Limb::left_thigh: return {J::pelvis, J::neck, J::left_hip, J::left_knee};
    case Limb::right_arm: return {J::right_wrist, J::right_elbow, J::right_shoulder, J::right_elbow};
    case Limb::right_leg: return {J::right_foot, J::right_knee, J::right_hip, J::right_knee};
    case Limb::right_upper_arm: return {J::right_shoulder, J::right_hip, J::right_shoulder, J::right_elbow};
    case Limb::right_thigh: return {J::pelvis, J::neck, J::right_hip, J::right_knee};
  }
  throw Error("unknown limb");
}

std::string_view profile_id(Profile p) { return p == Profile::paper ? "paper" : "official"; }

Profile profile_from_id(std::string_view id) {
  if (id == "paper") return Profile::paper;
  if (id == "official") return Profile::official;
  throw Error("unknown profile " + shown_text(id) + " (expected paper or official)");
}

double default_threshold(Profile p) { return p == Profile::paper ? 1e-4 : 1e-3; }

std::string Phrase::id() const {
  std::string out(type_id(type));
  auto add = [&out](std::string_view part) { out.append(":").append(part); };
  switch (type) {
    case PhraseType::pp: add(joint_id(a)); add(axis_id(axis)); break;
    case PhraseType::pdp: add(joint_id(a)); add(joint_id(b)); break;
    case PhraseType::prpp:
    case PhraseType::lop: add(joint_id(a)); add(joint_id(b)); add(axis_id(axis)); break;
    case PhraseType::lap: add(limb_id(limb)); break;
    case PhraseType::gvp: add(axis_id(axis)); break;
  }
  return out;
}

std::string Phrase::text(int sign) const {
  const std::string ja(a == Joint::none ? "" : joint_text(a));
  const std::string jb(b == Joint::none ? "" : joint_text(b));
  switch (type) {
    case PhraseType::pp: return ja + " moves " + axis_motion_word(axis, sign);
    case PhraseType::pdp: return ja + (sign > 0 ? " moves away from " : " moves towards ") + jb;
    case PhraseType::prpp:
    case PhraseType::lop: return ja + " is " + axis_relation(axis, sign) + " " + jb;
    case PhraseType::lap: return std::string(limb_text(limb)) + (sign > 0 ? " unbends" : " bends");
    case PhraseType::gvp: return "the person moves " + axis_motion_word(axis, sign);
  }
  return {};
}

std::string Phrase::flip_text(int first_sign, FlipWording wording) const {
  const std::string first = text(first_sign);
  const std::string jb(b == Joint::none ? "" : joint_text(b));
  switch (type) {
    case PhraseType::pp:
    case PhraseType::gvp: return first + " then " + axis_motion_word(axis, -first_sign);
    case PhraseType::pdp:
      if (first_sign > 0) return first + " then towards " + jb;
      return first + " then away from" + (wording == FlipWording::fixed ? " " + jb : "");
    case PhraseType::prpp:
    case PhraseType::lop: return first + ", then " + axis_relation(axis, -first_sign) + " " + jb;
    case PhraseType::lap: return first + (first_sign > 0 ? " then bends" : " then unbends");
  }
  return {};
}

std::vector<Joint> Phrase::joints() const {
  std::vector<Joint> all;
  switch (type) {
    case PhraseType::pp: all = {a, Joint::pelvis, Joint::left_hip, Joint::right_hip}; break;
    case PhraseType::pdp: all = {a, b}; break;
    case PhraseType::prpp:
    case PhraseType::lop: all = {a, b, Joint::left_hip, Joint::right_hip}; break;
    case PhraseType::lap: {
      const LimbVectors v = limb_vectors(limb);
      all = {v.v1_head, v.v1_tail, v.v2_head, v.v2_tail};
      break;
    }
    case PhraseType::gvp: all = {Joint::pelvis, Joint::left_hip, Joint::right_hip}; break;
  }
  std::vector<Joint> unique;
  for (Joint j : all)
    if (std::find(unique.begin(), unique.end(), j) == unique.end()) unique.push_back(j);
  return unique;
}

const Catalog& Catalog::get(Profile profile) {
  static const Catalog paper(Profile::paper, expand_rows());
  static const Catalog official(Profile::official, official_order(expand_rows()));
  return profile == Profile::paper ? paper : official;
}

std::array<int, kNumPhraseTypes> Catalog::type_counts() const {
  std::array<int, kNumPhraseTypes> counts{};
  for (const Phrase& p : phrases_) ++counts[static_cast<int>(p.type)];
  return counts;
}

}  // namespace kpe
