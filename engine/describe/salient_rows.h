// Which phrases a described KP timeline draws as rows (kp_timeline_svg.h), chosen from
// a description: so that a picture of a clip shows what moved most rather
// than all of its 392 phrases.
#pragma once

#include <span>
#include <vector>

#include "engine/describe/motion_description.h"

namespace kpe {

// The columns with a described run, of the `types` given (all when empty),
// most salient first (a column's salience is its largest run's,
// PhraseRun::salience), ties in column order; the first `top` of them (0:
// all). With `by_salience` false they come in column order once chosen.
std::vector<int> salient_rows(const MotionDescription& description, std::span<const PhraseType> types, int top,
                               bool by_salience, const Catalog& catalog);

}  // namespace kpe
