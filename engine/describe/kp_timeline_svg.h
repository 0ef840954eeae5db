// The KP timeline as an SVG picture, as the paper's figures draw it: phrases
// as rows grouped by type, frames as columns, +1 and -1 in two colours, 0
// blank, a time axis in seconds, row labels from the text forms.
#pragma once

#include <span>
#include <string>

#include "engine/kpg/phrase_runs.h"

namespace kpe {

struct TimelineOptions {
  std::string title;
  double fps = 30.0;
  // Rows only for phrases with a run of at least min_run frames (0: every
  // available phrase), so a clip's picture shows what happens in it.
  int min_run = 5;
};

// A standalone SVG document. Each phrase row is a <g class="phrase"
// data-phrase="ID"> inside a <g class="type" data-type="pp">; its cells are
// <rect class="pos"> / <rect class="neg"> spanning runs of equal classes.
std::string kp_timeline_svg(const KpSequence& seq, const Catalog& catalog, std::span<const uint8_t> available,
                            const TimelineOptions& options);

}  // namespace kpe
