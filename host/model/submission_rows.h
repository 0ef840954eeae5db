// What the host computes for one submission of a model graph (graph.h) and
// the device reads as buffer contents: the packed offsets of every layout
// and the row index of every op that moves rows (prefix_rows, prepend,
// add_positions, take_row, add_label_rows). A recording reads these, so it
// stays valid while the batch's shape (sequences, frames) repeats.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/model/graph.h"

namespace kpe::model {

inline constexpr size_t kLayouts = 5;  // the members of Layout

// The tables an op gathers from, by row: prefix_rows' tables stacked (where
// each starts, its rows), add_label_rows' one table; empty for other ops.
struct RowTables {
  std::vector<int64_t> starts, rows;
};

struct SubmissionRows {
  // Per layout, [sequences + 1]: sequence s owns rows offsets[s] ..
  std::array<std::vector<int64_t>, kLayouts> offsets;
  // Per op, one index array per gather or scatter it records, in order:
  //   prefix_rows [prefix rows]: its row of the stacked tables;
  //   prepend: [prefix rows] then [frames rows]: their rows in y (tokens);
  //   add_positions [rows of y]: each row's position in its sequence;
  //   take_row [sequences]: row `index` of each sequence of x;
  //   add_label_rows [rows of x], with labels: the label of each row's sequence.
  std::vector<std::vector<std::vector<uint32_t>>> indices;
  int64_t longest = 0;  // frames of the longest sequence
  bool labelled = false;

  const std::vector<int64_t>& of(Layout layout) const { return offsets[static_cast<size_t>(layout)]; }
  int64_t rows(Layout layout) const { return of(layout).back(); }
};

// Per layout, the packed offsets [sequences + 1] of sequences with `lengths` frames.
std::array<std::vector<int64_t>, kLayouts> layout_offsets(const Graph& graph, std::span<const int64_t> lengths);

// The rows of sequences with `lengths` frames (each >= 1) and `labels`
// (empty, or one per sequence) through `graph`, `tables` holding each op's
// RowTables. Throws kpe::Error for a label outside its table, or a
// prefix_rows op with a labelled table in a batch without labels.
SubmissionRows submission_rows(const Graph& graph, std::span<const int64_t> lengths, std::span<const int64_t> labels,
                               const std::vector<RowTables>& tables);

}  // namespace kpe::model
