#include "engine/io/pickle_machine.h"

#include <bit>

#include "engine/base/error.h"
#include "engine/base/format_bytes.h"
#include "engine/base/shown_text.h"
#include "engine/io/pickle_numpy.h"

namespace kpe::pickle {
namespace {

bool callable_of(const std::string& module, const std::string& name, Callable& out) {
  const bool multiarray = module == "numpy.core.multiarray" || module == "numpy._core.multiarray";
  if (multiarray && name == "_reconstruct") return out = Callable::reconstruct, true;
  if (multiarray && name == "scalar") return out = Callable::scalar, true;
  if (module == "numpy" && name == "ndarray") return out = Callable::ndarray, true;
  if (module == "numpy" && name == "dtype") return out = Callable::dtype, true;
  // Protocol 2 has no bytes opcodes: Python writes _codecs.encode(str, 'latin1'),
  // and bytes() for an empty one.
  if (module == "_codecs" && name == "encode") return out = Callable::codecs_encode, true;
  if ((module == "builtins" || module == "__builtin__") && name == "bytes") return out = Callable::bytes, true;
  return false;
}

// What the machine's bookkeeping costs beside the objects: a node is
// allocated on its own and owned through the arena's vector; a memo entry
// is a hash node and its bucket.
constexpr uint64_t kAllocationBytes = 16;
constexpr uint64_t kNodeBytes = sizeof(Node) + kAllocationBytes + sizeof(std::unique_ptr<Node>);
constexpr uint64_t kMemoEntryBytes = 48;

}  // namespace

void PickleMachine::charge(uint64_t bytes) {
  // budget_ - charged_ cannot wrap: charged_ never passes budget_.
  if (bytes > budget_ - charged_)
    fail("would hold more than " + format_bytes(budget_) + " in memory, the most kpe allows for a pickle of " +
         format_bytes(in_.size()) + ": " + format_bytes(kPickleBaseBytes) + " + " +
         std::to_string(kPickleBytesPerByte) + " bytes per byte");
  charged_ += bytes;
}

void PickleMachine::fail(const std::string& problem) const {
  throw InputError(source_ + ": pickle at byte " + std::to_string(base_ + op_at_) + ": " + problem);
}

NodePtr PickleMachine::new_node(Node::Type type) {
  charge(kNodeBytes);
  nodes_.push_back(std::make_unique<Node>());
  nodes_.back()->type = type;
  return nodes_.back().get();
}

NodePtr PickleMachine::value_node(PickleValue::Kind kind) {
  NodePtr n = new_node();
  n->kind = kind;
  return n;
}

const uint8_t* PickleMachine::take(uint64_t n) {
  if (n > in_.size() - pos_) {
    op_at_ = in_.size();
    fail("truncated");
  }
  const auto* p = reinterpret_cast<const uint8_t*>(in_.data() + pos_);
  pos_ += n;
  return p;
}

uint64_t PickleMachine::unsigned_le(int n) {
  const uint8_t* p = take(n);
  uint64_t v = 0;
  for (int i = n; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

std::string PickleMachine::take_string(uint64_t n) { return std::string(reinterpret_cast<const char*>(take(n)), n); }

std::string PickleMachine::take_line() {
  const size_t end = in_.find('\n', pos_);
  if (end == std::string_view::npos) {
    op_at_ = in_.size();
    fail("truncated");
  }
  std::string line(in_.substr(pos_, end - pos_));
  pos_ = end + 1;
  return line;
}

NodePtr PickleMachine::pop() {
  if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("pops an empty stack");
  NodePtr n = stack_.back();
  stack_.pop_back();
  return n;
}

NodePtr& PickleMachine::top() {
  if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("reads an empty stack");
  return stack_.back();
}

std::vector<NodePtr> PickleMachine::pop_mark() {
  if (marks_.empty()) fail("has no MARK");
  std::vector<NodePtr> items(stack_.begin() + marks_.back(), stack_.end());
  stack_.resize(marks_.back());
  marks_.pop_back();
  return items;
}

// A reference costs its slot whether it stays on the stack or moves into a
// list, tuple or dict.
void PickleMachine::push(NodePtr n) {
  charge(sizeof(NodePtr));
  stack_.push_back(n);
}

void PickleMachine::push_int(int64_t v) {
  auto n = value_node(PickleValue::Kind::integer);
  n->integer = v;
  push(n);
}

void PickleMachine::push_text(PickleValue::Kind kind, std::string text) {
  auto n = value_node(kind);
  n->text = std::move(text);
  push(n);
}

void PickleMachine::push_tuple(std::vector<NodePtr> items) {
  auto n = value_node(PickleValue::Kind::tuple);
  n->items = std::move(items);
  push(n);
}

void PickleMachine::memo_put(uint64_t index) {
  NodePtr value = top();
  if (!memo_.contains(index)) charge(kMemoEntryBytes);
  memo_[index] = value;
}

void PickleMachine::memo_get(uint64_t index) {
  const auto it = memo_.find(index);
  if (it == memo_.end()) fail("reads memo entry " + std::to_string(index) + " that was never stored");
  push(it->second);
}

void PickleMachine::set_items(Node& dict, std::vector<NodePtr> pairs) {
  if (!is_value(dict, PickleValue::Kind::dict)) fail("sets items on a non-dict");
  if (pairs.size() % 2) fail("sets a key without a value");
  dict.items.insert(dict.items.end(), pairs.begin(), pairs.end());
}

void PickleMachine::append(Node& list, std::vector<NodePtr> items) {
  if (!is_value(list, PickleValue::Kind::list)) fail("appends to a non-list");
  list.items.insert(list.items.end(), items.begin(), items.end());
}

void PickleMachine::global(const std::string& module, const std::string& name) {
  NodePtr n = new_node(Node::Type::callable);
  n->text = module + "." + name;
  if (!callable_of(module, name, n->callable))
    fail("global " + shown_text(n->text) + " is not allowed (kpe reads only NumPy arrays, dtypes and scalars)");
  push(n);
}

NodePtr PickleMachine::reduce(const Node& callable, const Node& args) {
  if (callable.type != Node::Type::callable) fail("calls something that is not an allowed global");
  if (!is_value(args, PickleValue::Kind::tuple)) fail("calls " + callable.text + " without an argument tuple");
  const auto& a = args.items;
  auto arg_is = [&](size_t i, PickleValue::Kind kind) { return i < a.size() && is_value(*a[i], kind); };
  switch (callable.callable) {
    case Callable::reconstruct: return numpy_reconstruct(*this, callable, a);
    case Callable::dtype:
      if (!arg_is(0, PickleValue::Kind::string)) fail("calls numpy.dtype without a type string");
      return numpy_dtype(*this, a[0]->text);
    case Callable::scalar: return numpy_scalar(*this, callable, a);
    case Callable::codecs_encode: {
      if (a.size() != 2 || !arg_is(0, PickleValue::Kind::string) || !arg_is(1, PickleValue::Kind::string) ||
          (a[1]->text != "latin1" && a[1]->text != "latin-1"))
        fail("calls _codecs.encode other than as (str, 'latin1')");
      // UTF-8 code points below 256 -> one byte each.
      const std::string& s = a[0]->text;
      charge(s.size());
      std::string out;
      for (size_t i = 0; i < s.size(); ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
          out.push_back(static_cast<char>(c));
        } else if ((c == 0xc2 || c == 0xc3) && i + 1 < s.size()) {
          out.push_back(static_cast<char>(((c & 0x03) << 6) | (static_cast<unsigned char>(s[++i]) & 0x3f)));
        } else {
          fail("calls _codecs.encode on a character beyond latin1");
        }
      }
      auto n = value_node(PickleValue::Kind::bytes);
      n->text = std::move(out);
      return n;
    }
    case Callable::bytes:
      if (!a.empty()) fail("calls bytes with arguments");
      return value_node(PickleValue::Kind::bytes);
    case Callable::ndarray:
      break;
  }
  fail("calls " + callable.text + " directly");
}

void PickleMachine::build(Node& target, const Node& state) {
  if (target.type == Node::Type::dtype) return build_dtype(*this, target, state);
  if (target.type == Node::Type::array) return build_array(*this, target, state);
  fail("sets the state of something that is not a NumPy array or dtype");
}

NodePtr PickleMachine::run() {
  while (true) {
    op_at_ = pos_;
    const uint8_t op = *take(1);
    switch (op) {
      case 0x80:  // PROTO
        if (*take(1) < 2) fail("protocol below 2, which kpe does not read");
        break;
      case 0x95: take(8); break;  // FRAME: its length is only a read-ahead hint
      case '}': push(value_node(PickleValue::Kind::dict)); break;
      case ']': push(value_node(PickleValue::Kind::list)); break;
      case ')': push(value_node(PickleValue::Kind::tuple)); break;
      case '(':
        charge(sizeof(size_t));
        marks_.push_back(stack_.size());
        break;
      case 'X': push_text(PickleValue::Kind::string, take_string(unsigned_le(4))); break;
      case 0x8c: push_text(PickleValue::Kind::string, take_string(unsigned_le(1))); break;
      case 0x8d: push_text(PickleValue::Kind::string, take_string(unsigned_le(8))); break;
      case 'B': push_text(PickleValue::Kind::bytes, take_string(unsigned_le(4))); break;
      case 'C': push_text(PickleValue::Kind::bytes, take_string(unsigned_le(1))); break;
      case 0x8e: push_text(PickleValue::Kind::bytes, take_string(unsigned_le(8))); break;
      case 'J': push_int(static_cast<int32_t>(unsigned_le(4))); break;
      case 'K': push_int(static_cast<int64_t>(unsigned_le(1))); break;
      case 'M': push_int(static_cast<int64_t>(unsigned_le(2))); break;
      case 0x8a: {  // LONG1: little-endian two's complement
        const int n = static_cast<int>(unsigned_le(1));
        if (n > 8) fail("an integer wider than 64 bits");
        uint64_t v = n ? unsigned_le(n) : 0;
        if (n > 0 && n < 8 && (v >> (8 * n - 1)) & 1) v |= ~uint64_t{0} << (8 * n);
        push_int(static_cast<int64_t>(v));
        break;
      }
      case 'G': {  // BINFLOAT: big endian
        const uint8_t* p = take(8);
        uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = (bits << 8) | p[i];
        auto n = value_node(PickleValue::Kind::real);
        n->real = std::bit_cast<double>(bits);
        push(n);
        break;
      }
      case 0x85: case 0x86: case 0x87: {  // TUPLE1, TUPLE2, TUPLE3
        std::vector<NodePtr> items(op - 0x84);
        for (size_t i = items.size(); i-- > 0;) items[i] = pop();
        push_tuple(std::move(items));
        break;
      }
      case 't': push_tuple(pop_mark()); break;
      case 0x88: case 0x89: {  // NEWTRUE, NEWFALSE
        auto n = value_node(PickleValue::Kind::boolean);
        n->boolean = op == 0x88;
        push(n);
        break;
      }
      case 'N': push(value_node(PickleValue::Kind::none)); break;
      case 'q': memo_put(unsigned_le(1)); break;
      case 'r': memo_put(unsigned_le(4)); break;
      case 0x94: memo_put(memo_.size()); break;  // MEMOIZE
      case 'h': memo_get(unsigned_le(1)); break;
      case 'j': memo_get(unsigned_le(4)); break;
      case 's': {
        NodePtr value = pop(), key = pop();
        set_items(*top(), {key, value});
        break;
      }
      case 'u': {
        std::vector<NodePtr> pairs = pop_mark();
        set_items(*top(), std::move(pairs));
        break;
      }
      case 'a': {
        NodePtr item = pop();
        append(*top(), {item});
        break;
      }
      case 'e': {
        std::vector<NodePtr> items = pop_mark();
        append(*top(), std::move(items));
        break;
      }
      case 'c': {
        std::string module = take_line();
        global(module, take_line());
        break;
      }
      case 0x93: {  // STACK_GLOBAL
        NodePtr name = pop(), module = pop();
        if (!is_value(*module, PickleValue::Kind::string) || !is_value(*name, PickleValue::Kind::string))
          fail("STACK_GLOBAL without module and name strings");
        global(module->text, name->text);
        break;
      }
      case 'R': {
        NodePtr args = pop();
        NodePtr& callable = top();
        callable = reduce(*callable, *args);
        break;
      }
      case 'b': {
        NodePtr state = pop();
        build(*top(), *state);
        break;
      }
      case '.':
        if (stack_.size() != 1 || !marks_.empty()) fail("stops with " + std::to_string(stack_.size()) + " objects on the stack");
        return stack_.back();
      default: {
        static const char* hex = "0123456789abcdef";
        fail(std::string("opcode 0x") + hex[op >> 4] + hex[op & 15] + " is not allowed");
      }
    }
  }
}

}  // namespace kpe::pickle
