// The edits of `kpe modify`: "SEQUENCE PHRASE SIGN FIRST LAST" sets one KP
// column to a class over input frames FIRST .. LAST (inclusive, 0-based).
// SEQUENCE is the first word (a name without spaces); SIGN, FIRST and LAST
// the last three; PHRASE the words between: a catalog identifier
// ("pp:left_wrist:ud") or one of the phrase's texts ("left wrist moves
// upwards"). SIGN is +1, -1 or 0; it applies to the phrase as named: the
// text of the negative class ("left wrist moves downwards") with +1 sets
// class -1 of its column, with -1 class +1.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "engine/kp/catalog.h"

namespace kpe::joint {

struct KpEdit {
  std::string sequence;
  int column = 0;
  int value = 0;  // the class set: -1, 0 or 1
  int64_t first = 0, last = 0;
};

// Throws InputError "--edit 'TEXT': ..." naming the part that is wrong
// (word count, phrase, sign, frames, FIRST > LAST).
KpEdit parse_kp_edit(std::string_view text, const Catalog& catalog);

}  // namespace kpe::joint
