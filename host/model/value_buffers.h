// Which values of a model graph may share one buffer: those whose lives do
// not overlap (a value lives from the first op that writes it, or the
// start for the graph's inputs, to the last op that reads or writes it, or
// the end for its outputs). A graph written one value per op output then
// needs only as much memory as its widest moment, not the sum of its values.
#pragma once

#include <vector>

#include "engine/model/graph.h"

namespace kpe::model {

// buffer_of[v] for every value v (-1 for a value no op touches), buffers
// numbered from 0. Values are placed first-fit in the order they are born,
// preferring a free buffer already used for values at least as wide.
std::vector<int> share_value_buffers(const Graph& graph);

}  // namespace kpe::model
