// The Kinematic Phrase catalog: which scalar indicator each KP column holds,
// its identifier and its two text forms. The column order is the released
// 392-phrase order; the table lives in catalog_kp392.inc.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/motion/joints.h"

namespace kpe {

enum class PhraseType { pp, pdp, prpp, lop, lap, gvp };
inline constexpr int kNumPhraseTypes = 6;
std::string_view type_id(PhraseType t);  // "pp", "pdp", ...

// Egocentric axes of a frame: right = normalize(rhip - lhip), up = +z,
// forward = up x right. Identifiers follow the released catalog.
enum class Axis { right, forward, up };
std::string_view axis_id(Axis a);  // "rl", "fb", "ud"

enum class Limb {
  left_arm, left_leg, left_upper_arm, left_thigh,
  right_arm, right_leg, right_upper_arm, right_thigh,
};
std::string_view limb_id(Limb l);    // "left_upper_arm"
std::string_view limb_text(Limb l);  // "left upper arm"

// The limb angle is the angle between v1 = x[v1_head] - x[v1_tail] and
// v2 = x[v2_head] - x[v2_tail].
struct LimbVectors {
  Joint v1_head, v1_tail, v2_head, v2_tail;
};
LimbVectors limb_vectors(Limb l);

// paper: the paper's definitions, threshold 1e-4 (the default).
// official: the released extraction code (PDP projects the pair vector on
// normalize(1,1,1); its GVP columns hold ud, rl, fb), threshold 1e-3.
enum class Profile { paper, official };
std::string_view profile_id(Profile p);
Profile profile_from_id(std::string_view id);  // throws kpe::Error
double default_threshold(Profile p);

enum class FlipWording { release, fixed };

struct Phrase {
  PhraseType type;
  Joint a = Joint::none;  // pp: the joint; pdp/prpp/lop: first joint
  Joint b = Joint::none;  // pdp/prpp/lop: second joint
  Axis axis = Axis::right;  // pp, prpp, lop, gvp
  Limb limb = Limb::left_arm;  // lap

  // "pp:left_wrist:rl", "pdp:left_wrist:right_wrist", "lap:left_arm", "gvp:ud"
  std::string id() const;
  // Text for class +1 (sign > 0) or -1 (sign < 0), worded as in KPG prompts:
  // "left wrist moves upwards", "left wrist is below head", "left arm bends".
  std::string text(int sign) const;
  // The sign change from `first_sign` to its opposite, worded as in KPG flip
  // prompts: "left wrist moves upwards then downwards", "left wrist is above
  // head, then below head", "left arm bends then unbends". The release words
  // PDP flips that start with "towards" as "X moves towards Y then away from"
  // (no second joint); FlipWording::fixed completes them.
  std::string flip_text(int first_sign, FlipWording wording) const;
  // Every joint the indicator reads (without duplicates).
  std::vector<Joint> joints() const;
};

class Catalog {
 public:
  static const Catalog& get(Profile profile);

  const std::vector<Phrase>& phrases() const { return phrases_; }
  int size() const { return static_cast<int>(phrases_.size()); }
  const Phrase& operator[](int column) const { return phrases_[column]; }
  Profile profile() const { return profile_; }
  // Number of columns of each type (indexed by PhraseType).
  std::array<int, kNumPhraseTypes> type_counts() const;

 private:
  Catalog(Profile profile, std::vector<Phrase> phrases)
      : profile_(profile), phrases_(std::move(phrases)) {}
  Profile profile_;
  std::vector<Phrase> phrases_;
};

inline constexpr int kNumPhrases = 392;

}  // namespace kpe
