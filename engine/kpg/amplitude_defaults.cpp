// The default minimum amplitudes of the amplitude criteria
// (amplitude_criterion.h), alone in this file so that a calibration replaces
// only it.
//
// PROVISIONAL until calibration on the joint-space training split (issue
// 21): round values of the size a person notices (a hand moved by a few
// centimetres, a limb bent by some 17 degrees, a step of 16 cm), well above
// a 1 cm sway, not yet measured against labelled clips.
#include "engine/kpg/amplitude_criterion.h"

namespace kpe {

const PerType& default_min_amplitude_per_height() {
  // Indexed by PhraseType: pp, pdp, prpp, lop, lap, gvp.
  static const PerType defaults{
      0.04,  // pp: metres per metre of standing height (6.4 cm at 1.6 m)
      0.04,  // pdp: metres per metre of height
      0.02,  // prpp: margin, metres per metre of height
      0.02,  // lop: margin, metres per metre of height
      0.3,   // lap: radians (17 degrees), whatever the body's size
      0.1,   // gvp: metres per metre of height travelled
  };
  return defaults;
}

}  // namespace kpe
