#include "engine/io/pickle.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <unordered_map>
#include <unordered_set>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

static_assert(std::endian::native == std::endian::little, "arrays are rebuilt little endian");

// A NumPy dtype as pickled: numpy.dtype('f4', False, True) then BUILD with
// its byte order.
struct Dtype {
  char kind = 0;
  int itemsize = 0;
  char byte_order = '|';  // '<', '>', '|' (not applicable) or '=' (native)
};

// The globals a NumPy pickle needs; every other one is refused.
enum class Callable { reconstruct, ndarray, dtype, scalar, codecs_encode, bytes };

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
// all belong to the unpickler's arena rather than to each other.
using NodePtr = Node*;

bool is_value(const Node& n, PickleValue::Kind kind) { return n.type == Node::Type::value && n.kind == kind; }

void swap_bytes(uint8_t* data, size_t count, int itemsize) {
  for (size_t i = 0; i < count; ++i) std::reverse(data + i * itemsize, data + (i + 1) * itemsize);
}

// For each element in C order, its index in Fortran order.
std::vector<size_t> fortran_positions(const std::vector<int64_t>& shape, size_t count) {
  std::vector<size_t> stride(shape.size(), 1);
  for (size_t k = 1; k < shape.size(); ++k) stride[k] = stride[k - 1] * static_cast<size_t>(shape[k - 1]);
  std::vector<size_t> out(count);
  std::vector<int64_t> index(shape.size(), 0);
  for (size_t i = 0; i < count; ++i) {
    size_t f = 0;
    for (size_t k = 0; k < shape.size(); ++k) f += static_cast<size_t>(index[k]) * stride[k];
    out[i] = f;
    for (size_t k = shape.size(); k-- > 0;) {
      if (++index[k] < shape[k]) break;
      index[k] = 0;
    }
  }
  return out;
}

class Unpickler {
 public:
  Unpickler(std::string_view bytes, const std::string& source, uint64_t base)
      : in_(bytes), source_(source), base_(base) {}

  NodePtr run();  // the result; valid while the Unpickler lives

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(source_ + ": pickle at byte " + std::to_string(base_ + op_at_) + ": " + problem);
  }
  const uint8_t* take(uint64_t n) {
    if (n > in_.size() - pos_) {
      op_at_ = in_.size();
      fail("truncated");
    }
    const auto* p = reinterpret_cast<const uint8_t*>(in_.data() + pos_);
    pos_ += n;
    return p;
  }
  uint64_t unsigned_le(int n) {
    const uint8_t* p = take(n);
    uint64_t v = 0;
    for (int i = n; i-- > 0;) v = (v << 8) | p[i];
    return v;
  }
  std::string take_string(uint64_t n) { return std::string(reinterpret_cast<const char*>(take(n)), n); }
  std::string take_line() {
    const size_t end = in_.find('\n', pos_);
    if (end == std::string_view::npos) {
      op_at_ = in_.size();
      fail("truncated");
    }
    std::string line(in_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return line;
  }

  NodePtr pop() {
    if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("pops an empty stack");
    NodePtr n = stack_.back();
    stack_.pop_back();
    return n;
  }
  NodePtr& top() {
    if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("reads an empty stack");
    return stack_.back();
  }
  // The objects pushed since the last MARK, which is removed.
  std::vector<NodePtr> pop_mark() {
    if (marks_.empty()) fail("has no MARK");
    std::vector<NodePtr> items(stack_.begin() + marks_.back(), stack_.end());
    stack_.resize(marks_.back());
    marks_.pop_back();
    return items;
  }
  NodePtr new_node(Node::Type type = Node::Type::value) {
    nodes_.push_back(std::make_unique<Node>());
    nodes_.back()->type = type;
    return nodes_.back().get();
  }
  NodePtr value_node(PickleValue::Kind kind) {
    NodePtr n = new_node();
    n->kind = kind;
    return n;
  }
  void push(NodePtr n) { stack_.push_back(n); }
  void push_int(int64_t v) {
    auto n = value_node(PickleValue::Kind::integer);
    n->integer = v;
    push(n);
  }
  void push_text(PickleValue::Kind kind, std::string text) {
    auto n = value_node(kind);
    n->text = std::move(text);
    push(n);
  }
  void push_tuple(std::vector<NodePtr> items) {
    auto n = value_node(PickleValue::Kind::tuple);
    n->items = std::move(items);
    push(n);
  }
  void memo_put(uint64_t index) { memo_[index] = top(); }
  void memo_get(uint64_t index) {
    const auto it = memo_.find(index);
    if (it == memo_.end()) fail("reads memo entry " + std::to_string(index) + " that was never stored");
    push(it->second);
  }
  void set_items(Node& dict, std::vector<NodePtr> pairs) {
    if (!is_value(dict, PickleValue::Kind::dict)) fail("sets items on a non-dict");
    if (pairs.size() % 2) fail("sets a key without a value");
    dict.items.insert(dict.items.end(), pairs.begin(), pairs.end());
  }
  void append(Node& list, std::vector<NodePtr> items) {
    if (!is_value(list, PickleValue::Kind::list)) fail("appends to a non-list");
    list.items.insert(list.items.end(), items.begin(), items.end());
  }
  void global(const std::string& module, const std::string& name) {
    NodePtr n = new_node(Node::Type::callable);
    n->text = module + "." + name;
    if (!callable_of(module, name, n->callable))
      fail("global " + shown_text(n->text) + " is not allowed (kpe reads only NumPy arrays, dtypes and scalars)");
    push(n);
  }

  Dtype dtype_of(const Node& n) {
    if (n.type != Node::Type::dtype) fail("gives an array or scalar something that is not a numpy.dtype");
    if (n.dtype.byte_order == 0) fail("uses numpy.dtype " + shown_text(n.text) + " without its state");
    return n.dtype;
  }
  NodePtr reduce(const Node& callable, const Node& args);
  void build(Node& target, const Node& state);
  void build_dtype(Node& dtype, const Node& state);
  void build_array(Node& array, const Node& state);
  std::vector<uint8_t> native_bytes(const std::string& raw, const Dtype& dtype, size_t count);

  std::string_view in_;
  const std::string& source_;
  uint64_t base_;
  size_t pos_ = 0;
  size_t op_at_ = 0;  // offset of the opcode being interpreted
  std::vector<NodePtr> stack_;
  std::vector<size_t> marks_;  // stack sizes at each open MARK
  std::unordered_map<uint64_t, NodePtr> memo_;
  std::vector<std::unique_ptr<Node>> nodes_;
};

std::vector<uint8_t> Unpickler::native_bytes(const std::string& raw, const Dtype& dtype, size_t count) {
  if (raw.size() != count * static_cast<size_t>(dtype.itemsize))
    fail("holds " + std::to_string(raw.size()) + " data bytes for " + std::to_string(count) + " elements of " +
         std::to_string(dtype.itemsize) + " bytes");
  std::vector<uint8_t> bytes(raw.begin(), raw.end());
  if (dtype.byte_order == '>' && dtype.itemsize > 1) swap_bytes(bytes.data(), count, dtype.itemsize);
  return bytes;
}

NodePtr Unpickler::reduce(const Node& callable, const Node& args) {
  if (callable.type != Node::Type::callable) fail("calls something that is not an allowed global");
  if (!is_value(args, PickleValue::Kind::tuple)) fail("calls " + callable.text + " without an argument tuple");
  const auto& a = args.items;
  auto arg_is = [&](size_t i, PickleValue::Kind kind) { return i < a.size() && is_value(*a[i], kind); };
  switch (callable.callable) {
    case Callable::reconstruct: {
      if (a.size() != 3 || a[0]->type != Node::Type::callable || a[0]->callable != Callable::ndarray)
        fail("calls " + callable.text + " for something other than numpy.ndarray");
      NodePtr n = new_node(Node::Type::array);
      return n;
    }
    case Callable::dtype: {
      if (!arg_is(0, PickleValue::Kind::string)) fail("calls numpy.dtype without a type string");
      const std::string& code = a[0]->text;
      NodePtr n = new_node(Node::Type::dtype);
      n->text = code;
      n->dtype.kind = code.empty() ? 0 : code[0];
      n->dtype.itemsize = code.size() > 1 ? std::atoi(code.c_str() + 1) : 0;
      n->dtype.byte_order = 0;  // set by BUILD
      const int size = n->dtype.itemsize;
      const bool known = (n->dtype.kind == 'f' && (size == 4 || size == 8)) ||
                         ((n->dtype.kind == 'i' || n->dtype.kind == 'u') &&
                          (size == 1 || size == 2 || size == 4 || size == 8)) ||
                         (n->dtype.kind == 'b' && size == 1) || (n->dtype.kind == 'O' && size == 8);
      if (!known) fail("uses numpy.dtype " + shown_text(code) + ", which kpe does not read");
      return n;
    }
    case Callable::scalar: {
      if (a.size() != 2) fail("calls " + callable.text + " without (dtype, data)");
      const Dtype dtype = dtype_of(*a[0]);
      if (dtype.kind == 'O') return a[1];
      if (!arg_is(1, PickleValue::Kind::bytes)) fail("gives " + callable.text + " no bytes");
      PickledArray one;
      one.kind = dtype.kind;
      one.itemsize = dtype.itemsize;
      one.bytes = native_bytes(a[1]->text, dtype, 1);
      auto n = value_node(dtype.kind == 'f'   ? PickleValue::Kind::real
                          : dtype.kind == 'b' ? PickleValue::Kind::boolean
                                              : PickleValue::Kind::integer);
      if (dtype.kind == 'f') n->real = one.to_doubles()[0];
      else if (dtype.kind == 'b') n->boolean = one.to_integers()[0] != 0;
      else n->integer = one.to_integers()[0];
      return n;
    }
    case Callable::codecs_encode: {
      if (a.size() != 2 || !arg_is(0, PickleValue::Kind::string) || !arg_is(1, PickleValue::Kind::string) ||
          (a[1]->text != "latin1" && a[1]->text != "latin-1"))
        fail("calls _codecs.encode other than as (str, 'latin1')");
      // UTF-8 code points below 256 -> one byte each.
      std::string out;
      const std::string& s = a[0]->text;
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

void Unpickler::build_dtype(Node& dtype, const Node& state) {
  // (version, byte order, subarray, names, fields, elsize, alignment, flags[, metadata])
  if (!is_value(state, PickleValue::Kind::tuple) || state.items.size() < 5 ||
      !is_value(*state.items[1], PickleValue::Kind::string) || state.items[1]->text.size() != 1)
    fail("gives numpy.dtype a state that is not (version, byte order, ...)");
  for (int i = 2; i <= 4; ++i)
    if (!is_value(*state.items[i], PickleValue::Kind::none))
      fail("uses a structured or sub-array numpy.dtype, which kpe does not read");
  const char order = state.items[1]->text[0];
  if (order != '<' && order != '>' && order != '|' && order != '=') fail("gives numpy.dtype byte order " + shown_text(state.items[1]->text));
  dtype.dtype.byte_order = order == '=' ? '<' : order;
}

void Unpickler::build_array(Node& array, const Node& state) {
  if (array.built) fail("sets the state of an array twice");
  // (version, shape, dtype, is_fortran, data), or the same without version.
  if (!is_value(state, PickleValue::Kind::tuple) || state.items.size() < 4 || state.items.size() > 5)
    fail("gives numpy.ndarray a state that is not (version, shape, dtype, fortran, data)");
  const size_t first = state.items.size() - 4;
  const Node& shape = *state.items[first];
  const Node& fortran = *state.items[first + 2];
  const Node& data = *state.items[first + 3];
  if (!is_value(shape, PickleValue::Kind::tuple)) fail("gives numpy.ndarray a shape that is not a tuple");
  size_t count = 1;
  for (const NodePtr& d : shape.items) {
    if (!is_value(*d, PickleValue::Kind::integer) || d->integer < 0 || d->integer > (int64_t{1} << 40))
      fail("gives numpy.ndarray a bad dimension");
    array.shape.push_back(d->integer);
    count *= static_cast<size_t>(d->integer);
    if (count > (size_t{1} << 40)) fail("gives numpy.ndarray too many elements");
  }
  if (!is_value(fortran, PickleValue::Kind::boolean)) fail("gives numpy.ndarray a Fortran flag that is not a bool");
  array.dtype = dtype_of(*state.items[first + 1]);
  const bool reorder = fortran.boolean && array.shape.size() > 1;
  const std::vector<size_t> positions = reorder ? fortran_positions(array.shape, count) : std::vector<size_t>{};
  if (array.dtype.kind == 'O') {
    if (!is_value(data, PickleValue::Kind::list) || data.items.size() != count)
      fail("gives an object array of " + std::to_string(count) + " elements no list of as many");
    array.objects = data.items;
    if (reorder)
      for (size_t i = 0; i < count; ++i) array.objects[i] = data.items[positions[i]];
  } else {
    if (!is_value(data, PickleValue::Kind::bytes)) fail("gives a numeric array no bytes");
    array.bytes = native_bytes(data.text, array.dtype, count);
    if (reorder) {
      const std::vector<uint8_t> stored = array.bytes;
      const size_t size = static_cast<size_t>(array.dtype.itemsize);
      for (size_t i = 0; i < count; ++i) std::memcpy(&array.bytes[i * size], &stored[positions[i] * size], size);
    }
  }
  array.built = true;
}

void Unpickler::build(Node& target, const Node& state) {
  if (target.type == Node::Type::dtype) return build_dtype(target, state);
  if (target.type == Node::Type::array) return build_array(target, state);
  fail("sets the state of something that is not a NumPy array or dtype");
}

NodePtr Unpickler::run() {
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
      case '(': marks_.push_back(stack_.size()); break;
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

// The result tree; every node converted once (a memo may share it), cycles
// and deep nesting refused.
class Converter {
 public:
  explicit Converter(const std::string& source) : source_(source) {}

  std::shared_ptr<const PickleValue> convert(NodePtr node, int depth = 0) {
    if (const auto it = done_.find(node); it != done_.end()) return it->second;
    if (depth > 512) fail("nests deeper than 512 levels");
    if (!open_.insert(node).second) fail("contains itself");
    auto v = std::make_shared<PickleValue>();
    switch (node->type) {
      case Node::Type::callable: fail("holds the global " + shown_text(node->text) + " as a value");
      case Node::Type::dtype: fail("holds a numpy.dtype outside an array");
      case Node::Type::array:
        if (!node->built) fail("holds a numpy.ndarray without its state");
        v->kind = PickleValue::Kind::array;
        v->array.shape = node->shape;
        v->array.kind = node->dtype.kind;
        v->array.itemsize = node->dtype.itemsize;
        v->array.bytes = std::move(node->bytes);
        for (const NodePtr& o : node->objects) v->array.objects.push_back(convert(o, depth + 1));
        break;
      case Node::Type::value:
        v->kind = node->kind;
        v->boolean = node->boolean;
        v->integer = node->integer;
        v->real = node->real;
        v->text = node->text;
        if (node->kind == PickleValue::Kind::dict) {
          for (size_t i = 0; i + 1 < node->items.size(); i += 2)
            v->entries.emplace_back(convert(node->items[i], depth + 1), convert(node->items[i + 1], depth + 1));
        } else {
          for (const NodePtr& item : node->items) v->items.push_back(convert(item, depth + 1));
        }
        break;
    }
    open_.erase(node);
    done_.emplace(node, v);
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(source_ + ": pickle " + problem); }
  const std::string& source_;
  std::unordered_map<const Node*, std::shared_ptr<const PickleValue>> done_;
  std::unordered_set<const Node*> open_;
};

}  // namespace

int64_t PickledArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

namespace {
template <typename T>
T element(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
}  // namespace

std::vector<double> PickledArray::to_doubles() const {
  if (kind != 'f') {
    const std::vector<int64_t> integers = to_integers();
    return {integers.begin(), integers.end()};
  }
  std::vector<double> out(static_cast<size_t>(size()));
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = itemsize == 4 ? element<float>(&bytes[i * 4]) : element<double>(&bytes[i * 8]);
  return out;
}

std::vector<int64_t> PickledArray::to_integers() const {
  if (kind != 'i' && kind != 'u' && kind != 'b')
    throw Error(std::string("array of kind '") + kind + "' read as integers");
  std::vector<int64_t> out(static_cast<size_t>(size()));
  for (size_t i = 0; i < out.size(); ++i) {
    const uint8_t* p = &bytes[i * static_cast<size_t>(itemsize)];
    const bool is_signed = kind == 'i';
    switch (itemsize) {
      case 1: out[i] = is_signed ? element<int8_t>(p) : element<uint8_t>(p); break;
      case 2: out[i] = is_signed ? element<int16_t>(p) : element<uint16_t>(p); break;
      case 4: out[i] = is_signed ? element<int32_t>(p) : element<uint32_t>(p); break;
      default: out[i] = element<int64_t>(p); break;  // uint64 above 2^63 wraps; no index is that large
    }
  }
  return out;
}

const PickleValue* PickleValue::find(std::string_view key) const {
  const PickleValue* found = nullptr;
  for (const auto& [k, v] : entries)  // the last one wins, as in Python
    if (k->kind == Kind::string && k->text == key) found = v.get();
  return found;
}

const char* kind_name(PickleValue::Kind kind) {
  switch (kind) {
    case PickleValue::Kind::none: return "None";
    case PickleValue::Kind::boolean: return "bool";
    case PickleValue::Kind::integer: return "int";
    case PickleValue::Kind::real: return "float";
    case PickleValue::Kind::string: return "str";
    case PickleValue::Kind::bytes: return "bytes";
    case PickleValue::Kind::list: return "list";
    case PickleValue::Kind::tuple: return "tuple";
    case PickleValue::Kind::dict: return "dict";
    case PickleValue::Kind::array: return "ndarray";
  }
  return "?";
}

PickleValue read_pickle(std::string_view bytes, const std::string& source, uint64_t base_offset) {
  Unpickler unpickler(bytes, source, base_offset);
  return *Converter(source).convert(unpickler.run());
}

PickleValue read_npy_pickle(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  const std::string file{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (file.size() < 10 || file.compare(0, 6, "\x93NUMPY") != 0) throw InputError(path + ": not a .npy file");
  const int major = static_cast<unsigned char>(file[6]);
  const size_t length_bytes = major == 1 ? 2 : 4;
  uint64_t header_length = 0;
  for (size_t i = length_bytes; i-- > 0;) header_length = (header_length << 8) | static_cast<unsigned char>(file[8 + i]);
  const size_t start = 8 + length_bytes + header_length;
  if (start > file.size()) throw InputError(path + ": .npy header is truncated");
  const std::string header = file.substr(8 + length_bytes, header_length);
  if (header.find("'descr': '|O'") == std::string::npos)
    throw InputError(path + ": .npy array is not of dtype object (no pickle in it)");
  PickleValue value = read_pickle(std::string_view(file).substr(start), path, start);
  if (value.kind == PickleValue::Kind::array && value.array.kind == 'O' && value.array.shape.empty())
    return *value.array.objects.at(0);
  return value;
}

}  // namespace kpe
