// The NumPy half of the restricted unpickler (see engine/io/pickle.h): the
// globals numpy.dtype, numpy.core.multiarray._reconstruct and .scalar, the
// BUILD states that give a dtype its byte order and an array its shape,
// dtype, order and data, and the rebuilt array in C order and native byte
// order. Failures go through the machine, which names the file and offset.
#pragma once

#include <string>
#include <vector>

#include "engine/io/pickle_machine.h"

namespace kpe::pickle {

// numpy.dtype(code, ...): a dtype without its byte order until BUILD.
NodePtr numpy_dtype(PickleMachine& m, const std::string& code);
// The dtype `n` is, with its state; fails for anything else.
Dtype dtype_of(PickleMachine& m, const Node& n);
// _reconstruct(numpy.ndarray, ...): an array without its state until BUILD.
NodePtr numpy_reconstruct(PickleMachine& m, const Node& callable, const std::vector<NodePtr>& args);
// scalar(dtype, data): the number (or, for an object dtype, the object).
NodePtr numpy_scalar(PickleMachine& m, const Node& callable, const std::vector<NodePtr>& args);

void build_dtype(PickleMachine& m, Node& dtype, const Node& state);
void build_array(PickleMachine& m, Node& array, const Node& state);

}  // namespace kpe::pickle
