// The default minimum amplitudes of the amplitude criteria
// (amplitude_criterion.h), alone in this file so that a calibration replaces
// only it.
//
// Calibrated on the joint-space training split (Bandai-Namco dataset-1 and
// the dataset-2 files whose number is not a multiple of 10; 2,814 clips) by
// tools/calibrate_amplitude.py: each value is the middle of the range under
// which the phrases the clips' content labels imply hold in >= 95% of the
// clips and the mirrored ones (the other hand, the other direction, travel
// for a motion on the spot) in <= 10%; docs/kpg.md has the method, the
// tables and the contents no value satisfies (pp: small bows and waves;
// lap: the "masculine" style's other arm; gvp: a bow's pelvis shift).
// Heights there are 1.38 to 1.44 m (the KP bone chain, not the body's top).
#include "engine/kpg/amplitude_criterion.h"

namespace kpe {

const PerType& default_min_amplitude_per_height() {
  // Indexed by PhraseType: pp, pdp, prpp, lop, lap, gvp.
  static const PerType defaults{
      0.08,   // pp: metres per metre of standing height (11 cm at 1.4 m)
      0.12,   // pdp: metres per metre of height (17 cm)
      0.08,   // prpp: margin, metres per metre of height (11 cm)
      0.064,  // lop: margin, metres per metre of height (9 cm)
      0.43,   // lap: radians (25 degrees), whatever the body's size
      0.15,   // gvp: metres per metre of height travelled (21 cm)
  };
  return defaults;
}

}  // namespace kpe
