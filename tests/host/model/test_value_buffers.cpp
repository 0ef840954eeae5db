// Which values of a graph share a buffer (host/model/value_buffers.h), on
// small graphs whose lives are read off by hand.
#include <gtest/gtest.h>

#include <vector>

#include "engine/model/graph.h"
#include "host/model/value_buffers.h"

namespace {

using namespace kpe::model;

Op& add_op(Graph& g, OpKind kind, ValueId y, ValueId x, ValueId b = kNoValue) {
  Op& op = g.add(kind, y);
  op.x = x;
  op.b = b;
  return op;
}

// in -> a -> b -> c, each read only by the next op: a value may take the
// buffer of one that died before the op that writes it, never of one that
// op reads.
TEST(ValueBuffers, AChainAlternatesTwoBuffers) {
  Graph g;
  const ValueId in = g.frames_input = g.add_value("in", Layout::frames, 4);
  const ValueId a = g.add_value("a", Layout::frames, 4), b = g.add_value("b", Layout::frames, 4),
                c = g.add_value("c", Layout::frames, 4);
  add_op(g, OpKind::linear, a, in);   // op 0: in dies
  add_op(g, OpKind::linear, b, a);    // op 1: b takes in's buffer
  add_op(g, OpKind::layer_norm, b, b);  // op 2: in place
  add_op(g, OpKind::linear, c, b);    // op 3: c takes a's
  g.outputs = {c};
  EXPECT_EQ(share_value_buffers(g), (std::vector<int>{0, 1, 0, 1}));
}

// A value read again later (a skip) keeps its buffer through the values
// born meanwhile; an output is never given away; an unused value has none.
TEST(ValueBuffers, LongLivesAndOutputsKeepTheirBuffers) {
  Graph g;
  const ValueId in = g.frames_input = g.add_value("in", Layout::frames, 4);
  const ValueId skip = g.add_value("skip", Layout::frames, 4), a = g.add_value("a", Layout::frames, 8),
                out = g.add_value("out", Layout::sequences, 4), b = g.add_value("b", Layout::frames, 4),
                unused = g.add_value("unused", Layout::frames, 4);
  add_op(g, OpKind::linear, skip, in);               // op 0
  add_op(g, OpKind::linear, a, skip);                // op 1: in's buffer is free
  add_op(g, OpKind::take_row, out, a);               // op 2
  add_op(g, OpKind::add_sequence_rows, b, skip, out);  // op 3: a died at 2, out lives on
  g.outputs = {out};
  const std::vector<int> buffer_of = share_value_buffers(g);
  EXPECT_EQ(buffer_of[a], buffer_of[in]);
  EXPECT_EQ(buffer_of[b], buffer_of[a]);
  EXPECT_NE(buffer_of[skip], buffer_of[in]);
  for (ValueId v : {in, skip, a, b}) EXPECT_NE(buffer_of[out], buffer_of[v]);
  EXPECT_EQ(buffer_of[unused], -1);
}

}  // namespace
