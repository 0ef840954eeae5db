// Which runs count as a phrase happening. The paper's rule (sign) counts
// every run of at least min_run frames, so a statue swaying by 1 cm passes
// 40% of KPG prompts; the amplitude criteria also ask for a size.
//   sign       length >= min_run (the paper, appendix E.2)
//   amplitude  and amplitude >= the type's minimum: a fraction of the
//              body's standing height for the metre types, radians for lap
//              (defaults calibrated on the joint-space training split,
//              docs/kpg.md); --min-amplitude TYPE=VALUE sets one in physical
//              units (metres, radians), for every body
//   adaptive   the amplitude minimum of the dynamic types raised to a share
//              of the sequence's own intensity, the largest amplitude of
//              any run of that type in it (motion_intensity.h), so a busy
//              motion is described by what moved most; never lowered (a
//              floor below it let still motions travel: a bow "moved
//              backwards" in every clip of the calibration); relations as
//              under amplitude
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <span>
#include <string_view>

#include "engine/kp/catalog.h"
#include "engine/kpg/run_amplitude.h"

namespace kpe {

enum class Criterion { sign, amplitude, adaptive };
std::string_view criterion_id(Criterion c);       // "sign", "amplitude", "adaptive"
Criterion criterion_from_id(std::string_view id);  // throws InputError naming the choices

using PerType = std::array<double, kNumPhraseTypes>;  // indexed by PhraseType

// The default minimum amplitudes: metres per metre of standing height for
// pp, pdp, prpp, lop and gvp; radians for lap.
const PerType& default_min_amplitude_per_height();

// Adaptive: the share of the type's intensity a run must reach.
inline constexpr double kAdaptiveShareOfIntensity = 0.25;

// Adaptive's minimum of a dynamic type: the amplitude `minimum`, raised to
// the share of the sequence's `intensity` of that type (never lowered).
inline double adaptive_minimum(double minimum, double intensity) {
  return std::max(minimum, kAdaptiveShareOfIntensity * intensity);
}

struct CriterionSettings {
  Criterion criterion = Criterion::sign;
  int min_run = 5;
  // --min-amplitude TYPE=VALUE (physical units); unset types take the
  // default times the body's height.
  std::array<std::optional<double>, kNumPhraseTypes> min_amplitude{};
};

// Parses "TYPE=VALUE" (a type id of catalog.h, a finite value >= 0) into
// `settings`; InputError "--min-amplitude: ..." otherwise.
void parse_min_amplitude(std::string_view text, CriterionSettings& settings);

// The body's standing height of a sequence in KP form ([frames, 17, 3],
// metres): the median over its first min(frames, kHeightFrames) frames of
// the bone chain head-neck-pelvis-hip-knee-ankle (the mean of both legs), as
// motion_plausibility.h measures it. Measured on the first frames so that a
// sequence read in pieces knows it from its first piece.
inline constexpr int64_t kHeightFrames = 30;
double standing_height(const float* kp_joints, int64_t frames);

// When a sequence's height is unknown (a KP file holds no motion).
inline constexpr double kReferenceHeight = 1.6;

// The minimum amplitude (margin for relations) of each type for one
// sequence, before any adaptive raise: 0 under sign.
PerType min_amplitudes(const CriterionSettings& settings, double height);

// Whether a run counts: length >= min_run and, except under sign,
// amplitude >= the type's minimum (adaptive: `intensity`, the largest run
// amplitude of each type in the sequence, raises it).
bool run_counts(const AmplitudeRun& run, PhraseType type, const CriterionSettings& settings,
                const PerType& minimum, const PerType& intensity);

// The margin a relation's runs are taken with (AmplitudeRunTracker): 0
// (the KP classes themselves) under sign and where the type's minimum does
// not exceed the extraction threshold, the type's minimum otherwise.
double relation_margin(PhraseType type, const CriterionSettings& settings, const PerType& minimum,
                       double extraction_threshold);

}  // namespace kpe
