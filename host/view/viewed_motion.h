// One sequence of a motion corpus as the viewer shows it: its first frames
// in KP form with their phrases extracted on the CPU, the phrase timeline
// and the description.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/describe/kp_timeline_svg.h"
#include "engine/describe/motion_description.h"
#include "engine/kp/extract.h"
#include "host/hdf5/corpus_file.h"

namespace kpe {

struct ViewedMotion {
  std::string name, text;      // as stored (text empty without /texts)
  double fps = 30.0;           // the sequence's own rate
  int64_t source_frames = 0;   // at that rate
  int64_t frames = 0;          // KP frames (30 fps) of the whole sequence
  int64_t shown_frames = 0;    // the first ones, embedded
  std::array<bool, kNumJoints> present{};  // the KP joints the skeleton has
  std::vector<float> joints;   // [shown_frames, 17, 3] KP form: metres, z up
  std::vector<int8_t> kp;      // [shown_frames, kNumPhrases]
  KpTimeline timeline;
  MotionDescription description;
  // [kNumPhrases] largest_run_amplitudes of the frames shown: the order of
  // the timeline's rows.
  std::vector<double> largest_amplitude;
};

// Reads sequences of `reader` and extracts their phrases with the CPU
// extractor (float64 reference, with indicators for the description's
// salience).
class ViewedMotionReader {
 public:
  ViewedMotionReader(const CorpusReader& reader, Profile profile, int min_run, ThreadPool& pool);
  ~ViewedMotionReader();

  // Sequence n up to its KP frame `max_frames` (its neighbour frame read
  // too, so that the phrases of the frames shown are those of the whole
  // sequence), with at most `max_cells` timeline cells and as many runs.
  ViewedMotion read(int64_t n, int64_t max_frames, int64_t max_cells) const;
  const std::vector<uint8_t>& available() const { return available_; }

 private:
  const CorpusReader& reader_;
  const Catalog& catalog_;
  int min_run_;
  ThreadPool& pool_;
  std::vector<uint8_t> available_;
  std::unique_ptr<Extractor> extractor_;
};

}  // namespace kpe
