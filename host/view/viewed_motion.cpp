#include "host/view/viewed_motion.h"

#include <algorithm>

#include "engine/kp/phrase_availability.h"
#include "engine/describe/timeline_rows.h"
#include "engine/motion/skeleton.h"
#include "host/extract/extractor_factory.h"

namespace kpe {

ViewedMotionReader::ViewedMotionReader(const CorpusReader& reader, Profile profile, int min_run, ThreadPool& pool)
    : reader_(reader),
      catalog_(Catalog::get(profile)),
      min_run_(min_run),
      pool_(pool),
      available_(phrase_availability(reader.skeleton(), catalog_)),
      extractor_(make_extractor("cpu", {profile, default_threshold(profile), available_}, pool)) {}

ViewedMotionReader::~ViewedMotionReader() = default;

ViewedMotion ViewedMotionReader::read(int64_t n, int64_t max_frames, int64_t max_cells) const {
  ViewedMotion m;
  m.name = reader_.names()[n];
  if (!reader_.texts().empty()) m.text = reader_.texts()[n];
  m.fps = reader_.sequence_format(n).fps;
  m.source_frames = reader_.source_offsets()[n + 1] - reader_.source_offsets()[n];
  m.frames = reader_.kp_lengths()[n];
  m.shown_frames = std::min(m.frames, std::max<int64_t>(max_frames, 2));
  for (int j = 0; j < kNumJoints; ++j) m.present[j] = reader_.skeleton().has(static_cast<Joint>(j));

  // The frames shown and, when the sequence goes on, the one after them:
  // a batch split after them, as a bulk run reads a long sequence.
  SequenceRange range;
  range.first = n;
  range.count = 1;
  range.frames = m.shown_frames;
  range.split_after = m.shown_frames < m.frames;
  range.end = m.shown_frames;
  MotionBatch batch;
  reader_.read_into(range, batch, pool_);
  std::vector<int8_t> kp(static_cast<size_t>(batch.frames()) * kNumPhrases);
  std::vector<float> indicators(kp.size());
  extractor_->extract(view_of(batch), {kp.data(), indicators.data()});
  kp.resize(static_cast<size_t>(m.shown_frames) * kNumPhrases);
  m.kp = std::move(kp);
  batch.joints.resize(static_cast<size_t>(m.shown_frames) * kNumJoints * 3);
  m.joints = std::move(batch.joints);

  const KpSequence seq{m.kp.data(), m.shown_frames};
  KpTimelineBuilder timeline(max_cells);
  timeline.add(seq, 0);
  m.timeline = timeline.finish(m.shown_frames);
  PhraseRunCollector runs(catalog_, available_, min_run_, max_cells);
  runs.add(seq, indicators.data(), 0);
  m.description = runs.finish(m.shown_frames, kKpFps);
  m.largest_amplitude = largest_run_amplitudes(seq, indicators.data(), catalog_, min_run_);
  return m;
}

}  // namespace kpe
