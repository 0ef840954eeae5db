// The KP timeline as an SVG picture, as the paper's figures draw it: phrases
// as rows grouped by type, frames as columns, +1 and -1 in two colours, 0
// blank, a time axis in seconds above and below the rows, row labels from
// the text forms.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/kpg/phrase_runs.h"

namespace kpe {

// The classes of a sequence as the picture draws them: each column's runs
// of +1 and -1 of any length, in time order (0 is blank). As many as the
// picture has cells: the output's size, not the input's.
struct KpTimeline {
  int64_t frames = 0;
  std::vector<std::vector<ValueRun>> columns = std::vector<std::vector<ValueRun>>(kNumPhrases);
  // The frames the cells cover: all `frames`, or the first ones only when
  // the sequence has more cells than the builder keeps (max_cells).
  int64_t drawn_frames = 0;
  int64_t max_cells = 0;
};

// The KpTimeline of a sequence that comes in pieces, in order (a long one is
// read and extracted in batches): the run open in each column goes on in
// the next piece. A sequence that flickers has a cell per frame and column,
// so the cells kept are bounded: once `max_cells` have ended, the runs open
// then end there and the rest is not drawn.
class KpTimelineBuilder {
 public:
  explicit KpTimelineBuilder(int64_t max_cells = INT64_MAX) : max_cells_(max_cells) {}
  // The frames of the sequence from `first_frame` on.
  void add(const KpSequence& piece, int64_t first_frame);
  // After the last piece, of a sequence of `frames` frames.
  KpTimeline finish(int64_t frames);

 private:
  void end_open_runs(int64_t frames);

  std::vector<RunTracker> runs_ = std::vector<RunTracker>(kNumPhrases);
  KpTimeline timeline_;
  int64_t max_cells_;
  int64_t cells_ = 0;
  std::optional<int64_t> stopped_at_;
};

// The KpTimeline of a whole sequence.
KpTimeline kp_timeline(const KpSequence& seq);

struct TimelineOptions {
  std::string title;
  double fps = 30.0;
  // Rows only for phrases with a run of at least min_run frames (0: every
  // available phrase), so a clip's picture shows what happens in it.
  int min_run = 5;
  // Or exactly these columns (salient_rows.h), grouped by type, in this
  // order within a type.
  std::optional<std::vector<int>> rows;
};

// A standalone SVG document. Each phrase row is a <g class="phrase"
// data-phrase="ID"> inside a <g class="type" data-type="pp">; its cells are
// <rect class="pos"> / <rect class="neg"> spanning runs of equal classes.
std::string kp_timeline_svg(const KpTimeline& timeline, const Catalog& catalog, std::span<const uint8_t> available,
                            const TimelineOptions& options);

}  // namespace kpe
