// The restricted unpickler's machine (see engine/io/pickle.h): its objects,
// stack, memo and the opcode loop that interprets one pickle. The NumPy
// globals it allows are rebuilt by engine/io/pickle_numpy.h, which creates
// objects and fails through the machine so that every message names the
// file and the byte offset of the opcode.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/io/pickle.h"

namespace kpe::pickle {

// A NumPy dtype as pickled: numpy.dtype('f4', False, True) then BUILD with
// its byte order.
struct Dtype {
  char kind = 0;
  int itemsize = 0;
  char byte_order = '|';  // '<', '>', '|' (not applicable) or '=' (native)
};

// The globals a NumPy pickle needs; every other one is refused.
enum class Callable { reconstruct, ndarray, dtype, scalar, codecs_encode, bytes };

// One object of the interpreted pickle. Values that only exist while the
// pickle is read (callables, dtypes) are refused where the result holds them.
struct Node {
  enum class Type { value, callable, dtype, array };
  Type type = Type::value;
  PickleValue::Kind kind = PickleValue::Kind::none;  // Type::value
  bool boolean = false;
  int64_t integer = 0;
  double real = 0.0;
  std::string text;                          // string, bytes; the global's name
  std::vector<Node*> items;                  // list, tuple; dict: key, value, key, value ...
  Callable callable{};
  Dtype dtype;                               // dtype, array
  bool built = false;                        // array: BUILD gave it its state
  std::vector<int64_t> shape;                // array
  std::vector<uint8_t> bytes;                // numeric array
  std::vector<Node*> objects;                // object array
};
// Nodes point at each other (a memo can make a list hold itself), so they
// all belong to the machine's arena rather than to each other.
using NodePtr = Node*;

inline bool is_value(const Node& n, PickleValue::Kind kind) {
  return n.type == Node::Type::value && n.kind == kind;
}

class PickleMachine {
 public:
  // `source` names the file in messages, `base` is where the pickle starts
  // in it.
  PickleMachine(std::string_view bytes, const std::string& source, uint64_t base)
      : in_(bytes), source_(source), base_(base), budget_(pickle_memory_bound(bytes.size())) {}

  NodePtr run();  // the result; valid while the machine lives

  // InputError "SOURCE: pickle at byte N: PROBLEM", N the file offset of the
  // opcode being interpreted.
  [[noreturn]] void fail(const std::string& problem) const;
  // Counts `bytes` the reading is about to hold (objects, their references,
  // memo entries, array data) against pickle_memory_bound, and fails past
  // it, before they are allocated.
  void charge(uint64_t bytes);
  uint64_t bound() const { return budget_; }
  uint64_t size() const { return in_.size(); }
  NodePtr new_node(Node::Type type = Node::Type::value);
  NodePtr value_node(PickleValue::Kind kind);

 private:
  const uint8_t* take(uint64_t n);
  uint64_t unsigned_le(int n);
  std::string take_string(uint64_t n);
  std::string take_line();

  NodePtr pop();
  NodePtr& top();
  std::vector<NodePtr> pop_mark();  // the objects pushed since the last MARK, which is removed
  void push(NodePtr n);
  void push_int(int64_t v);
  void push_text(PickleValue::Kind kind, std::string text);
  void push_tuple(std::vector<NodePtr> items);
  void memo_put(uint64_t index);
  void memo_get(uint64_t index);
  void set_items(Node& dict, std::vector<NodePtr> pairs);
  void append(Node& list, std::vector<NodePtr> items);
  void global(const std::string& module, const std::string& name);
  NodePtr reduce(const Node& callable, const Node& args);
  void build(Node& target, const Node& state);

  std::string_view in_;
  const std::string& source_;
  uint64_t base_;
  size_t pos_ = 0;
  size_t op_at_ = 0;  // offset of the opcode being interpreted
  uint64_t budget_;
  uint64_t charged_ = 0;
  std::vector<NodePtr> stack_;
  std::vector<size_t> marks_;  // stack sizes at each open MARK
  std::unordered_map<uint64_t, NodePtr> memo_;
  std::vector<std::unique_ptr<Node>> nodes_;
};

}  // namespace kpe::pickle
