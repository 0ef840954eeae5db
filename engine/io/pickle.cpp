#include "engine/io/pickle.h"

#include <memory>
#include <span>
#include <unordered_map>
#include <unordered_set>

#include "engine/base/error.h"
#include "engine/base/format_bytes.h"
#include "engine/base/shown_text.h"
#include "engine/io/byte_reader.h"
#include "engine/io/pickle_machine.h"

namespace kpe {
namespace {

using pickle::Node;
using pickle::NodePtr;

// What a converted value costs beside its text and data: itself in its
// make_shared block, and its entry in the table of converted nodes.
constexpr uint64_t kValueBytes = sizeof(PickleValue) + 32;
constexpr uint64_t kConvertedEntryBytes = 64;

// The result tree; every node converted once (a memo may share it), cycles
// and deep nesting refused. What the tree holds is charged to the machine;
// what it expands to, a shared value counted at every reference to it, is
// bounded the same way (pickle_memory_bound).
class Converter {
 public:
  Converter(pickle::PickleMachine& machine, const std::string& source) : machine_(machine), source_(source) {}

  std::shared_ptr<const PickleValue> convert(NodePtr root) { return convert(root, 0).value; }

 private:
  struct Converted {
    std::shared_ptr<const PickleValue> value;
    uint64_t expanded = 0;  // bytes of the value and all it holds, shared ones at each reference
  };

  Converted convert(NodePtr node, int depth) {
    if (const auto it = done_.find(node); it != done_.end()) return it->second;
    if (depth > 512) fail("nests deeper than 512 levels");
    if (!open_.insert(node).second) fail("contains itself");
    machine_.charge(kValueBytes + kConvertedEntryBytes);
    auto v = std::make_shared<PickleValue>();
    Converted out{v, kValueBytes + node->text.size() + node->bytes.size()};
    // Each child's expansion is at most the bound (or it failed), so the
    // sum checked after every addition cannot wrap.
    const auto child = [&](NodePtr n) {
      machine_.charge(sizeof(std::shared_ptr<const PickleValue>));
      Converted c = convert(n, depth + 1);
      out.expanded += c.expanded;
      if (out.expanded > machine_.bound())
        fail("expands to more than " + format_bytes(machine_.bound()) +
             " (a value the memo shares counted at each reference), the most kpe allows for a pickle of " +
             format_bytes(machine_.size()));
      return c.value;
    };
    switch (node->type) {
      case Node::Type::callable: fail("holds the global " + shown_text(node->text) + " as a value");
      case Node::Type::dtype: fail("holds a numpy.dtype outside an array");
      case Node::Type::array:
        if (!node->built) fail("holds a numpy.ndarray without its state");
        v->kind = PickleValue::Kind::array;
        v->array.shape = std::move(node->shape);
        v->array.kind = node->dtype.kind;
        v->array.itemsize = node->dtype.itemsize;
        v->array.bytes = std::move(node->bytes);
        for (const NodePtr& o : node->objects) v->array.objects.push_back(child(o));
        break;
      case Node::Type::value:
        v->kind = node->kind;
        v->boolean = node->boolean;
        v->integer = node->integer;
        v->real = node->real;
        v->text = std::move(node->text);  // each node is converted once
        if (node->kind == PickleValue::Kind::dict) {
          for (size_t i = 0; i + 1 < node->items.size(); i += 2) {
            auto key = child(node->items[i]);
            v->entries.emplace_back(std::move(key), child(node->items[i + 1]));
          }
        } else {
          for (const NodePtr& item : node->items) v->items.push_back(child(item));
        }
        break;
    }
    open_.erase(node);
    done_.emplace(node, out);
    return out;
  }

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(source_ + ": pickle " + problem); }
  pickle::PickleMachine& machine_;
  const std::string& source_;
  std::unordered_map<const Node*, Converted> done_;
  std::unordered_set<const Node*> open_;
};

}  // namespace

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
  pickle::PickleMachine machine(bytes, source, base_offset);
  return *Converter(machine, source).convert(machine.run());
}

PickleValue read_npy_pickle(const std::string& path) {
  // Read at its size in one piece: a read that grows its buffer as it goes
  // holds up to twice the file.
  FileByteReader reader(path);
  std::string file(reader.size(), '\0');
  file.resize(reader.read(std::as_writable_bytes(std::span(file.data(), file.size()))));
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
