#include "engine/io/pickle.h"

#include <fstream>
#include <iterator>
#include <memory>
#include <unordered_map>
#include <unordered_set>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/io/pickle_machine.h"

namespace kpe {
namespace {

using pickle::Node;
using pickle::NodePtr;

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
  return *Converter(source).convert(machine.run());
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
