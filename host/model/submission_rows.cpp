#include "host/model/submission_rows.h"

#include <algorithm>
#include <string>

#include "engine/base/error.h"

namespace kpe::model {
namespace {

uint32_t word(int64_t row) { return static_cast<uint32_t>(row); }

int64_t checked_label(int64_t label, int64_t rows, size_t op, int64_t sequence) {
  if (label < 0 || label >= rows)
    throw Error("graph op " + std::to_string(op) + ": sequence " + std::to_string(sequence) + " has label " +
                std::to_string(label) + ", outside the table's " + std::to_string(rows) + " rows");
  return label;
}

std::vector<std::vector<uint32_t>> op_indices(const Graph& graph, size_t i, const SubmissionRows& rows,
                                              std::span<const int64_t> labels, const RowTables& tables) {
  const Op& op = graph.ops[i];
  const int64_t sequences = static_cast<int64_t>(rows.of(Layout::frames).size()) - 1, prefix = graph.prefix_tokens;
  // Each row of `layout` as (sequence, row within it).
  const auto per_row = [&](Layout layout, auto&& index_of) {
    const std::vector<int64_t>& offsets = rows.of(layout);
    std::vector<uint32_t> index;
    index.reserve(offsets.back());
    for (int64_t s = 0; s < sequences; ++s)
      for (int64_t r = 0; r < offsets[s + 1] - offsets[s]; ++r) index.push_back(word(index_of(s, r)));
    return index;
  };
  switch (op.kind) {
    case OpKind::prefix_rows: {
      for (size_t p = 0; p < op.labelled.size(); ++p)
        if (op.labelled[p] && labels.empty())
          throw Error("graph op " + std::to_string(i) + ": prefix token " + std::to_string(p) +
                      " is a class's row and the batch has no labels");
      return {per_row(Layout::prefix, [&](int64_t s, int64_t p) {
        const int64_t row = op.labelled[p] ? checked_label(labels[s], tables.rows[p], i, s) : 0;
        return tables.starts[p] + row;
      })};
    }
    case OpKind::prepend: {
      const std::vector<int64_t>& tokens = rows.of(Layout::tokens);
      return {per_row(Layout::prefix, [&](int64_t s, int64_t p) { return tokens[s] + p; }),
              per_row(Layout::frames, [&](int64_t s, int64_t f) { return tokens[s] + prefix + f; })};
    }
    case OpKind::add_positions:
      return {per_row(graph.values[op.y].layout, [](int64_t, int64_t r) { return r; })};
    case OpKind::take_row: {
      const std::vector<int64_t>& x = rows.of(graph.values[op.x].layout);
      return {per_row(Layout::sequences, [&](int64_t s, int64_t) { return x[s] + op.index; })};
    }
    case OpKind::add_label_rows:
      if (labels.empty()) return {};
      return {per_row(graph.values[op.x].layout,
                      [&](int64_t s, int64_t) { return checked_label(labels[s], tables.rows[0], i, s); })};
    default:
      return {};
  }
}

}  // namespace

std::array<std::vector<int64_t>, kLayouts> layout_offsets(const Graph& graph, std::span<const int64_t> lengths) {
  std::array<std::vector<int64_t>, kLayouts> all;
  for (size_t l = 0; l < kLayouts; ++l) {
    std::vector<int64_t>& offsets = all[l];
    offsets.assign(1, 0);
    for (int64_t length : lengths)
      offsets.push_back(offsets.back() + rows_per_sequence(graph, static_cast<Layout>(l), length));
  }
  return all;
}

SubmissionRows submission_rows(const Graph& graph, std::span<const int64_t> lengths, std::span<const int64_t> labels,
                               const std::vector<RowTables>& tables) {
  SubmissionRows rows;
  rows.offsets = layout_offsets(graph, lengths);
  rows.labelled = !labels.empty();
  for (int64_t length : lengths) rows.longest = std::max(rows.longest, length);
  for (size_t i = 0; i < graph.ops.size(); ++i) rows.indices.push_back(op_indices(graph, i, rows, labels, tables[i]));
  return rows;
}

}  // namespace kpe::model
