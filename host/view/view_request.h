// What `kpe view` and kpe.view are asked: a motion corpus, the sequences to
// show, the corpus to compare it with, and the limits that keep the page
// small whatever the corpus holds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"

namespace kpe {

struct ViewRequest {
  std::string input;               // motion corpus .h5
  std::vector<std::string> names;  // the sequences shown; empty: the first ones, up to max_sequences
  std::string compare;             // a second corpus holding the same names (decoded, modified...), or empty
  // Sequences embedded when no name is given, and KP frames (30 fps)
  // embedded in all: a sequence past the frame budget is shown up to it,
  // and the sequences after it are left out (the page says which).
  int64_t max_sequences = 50;
  int64_t max_frames = 18000;
  // Timeline cells and description runs embedded in all (each about 15
  // bytes of the page): a motion that flickers is drawn up to where they
  // run out.
  int64_t max_cells = 400000;
  int min_run = 5;
  Profile profile = Profile::paper;
  int threads = 0;
};

}  // namespace kpe
