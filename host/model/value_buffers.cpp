#include "host/model/value_buffers.h"

#include <algorithm>
#include <limits>

namespace kpe::model {
namespace {

constexpr int kStart = -1;

}  // namespace

std::vector<int> share_value_buffers(const Graph& graph) {
  const size_t count = graph.values.size();
  const int end = static_cast<int>(graph.ops.size());
  std::vector<int> born(count, std::numeric_limits<int>::max()), last(count, -2);
  const auto touch = [&](ValueId v, int at) {
    if (v == kNoValue) return;
    born[v] = std::min(born[v], at);
    last[v] = std::max(last[v], at);
  };
  for (ValueId input : {graph.frames_input, graph.memory_input}) touch(input, kStart);
  for (int i = 0; i < end; ++i) {
    const Op& op = graph.ops[i];
    for (ValueId v : {op.x, op.b, op.residual, op.y}) touch(v, i);
  }
  for (ValueId output : graph.outputs) touch(output, end);

  std::vector<ValueId> order;
  for (size_t v = 0; v < count; ++v)
    if (last[v] >= kStart) order.push_back(static_cast<ValueId>(v));
  std::stable_sort(order.begin(), order.end(), [&](ValueId a, ValueId b) { return born[a] < born[b]; });
  // Per buffer: the last op its current value is touched at, and the widest
  // value it held.
  std::vector<int> free_after;
  std::vector<int64_t> widest;
  std::vector<int> buffer_of(count, -1);
  for (ValueId v : order) {
    int chosen = -1;
    for (size_t b = 0; b < free_after.size(); ++b) {
      // A value born at op i may not take the buffer of one that op reads.
      if (free_after[b] >= born[v]) continue;
      const bool wide_enough = widest[b] >= graph.values[v].width;
      if (chosen < 0 || (wide_enough && widest[chosen] < graph.values[v].width)) chosen = static_cast<int>(b);
      if (wide_enough) break;
    }
    if (chosen < 0) {
      chosen = static_cast<int>(free_after.size());
      free_after.push_back(0);
      widest.push_back(0);
    }
    free_after[chosen] = last[v];
    widest[chosen] = std::max(widest[chosen], graph.values[v].width);
    buffer_of[v] = chosen;
  }
  return buffer_of;
}

}  // namespace kpe::model
