#include "engine/io/pickle_numpy.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace pickle {
namespace {

static_assert(std::endian::native == std::endian::little, "arrays are rebuilt little endian");

void swap_bytes(uint8_t* data, size_t count, int itemsize) {
  for (size_t i = 0; i < count; ++i) std::reverse(data + i * itemsize, data + (i + 1) * itemsize);
}

// Calls `f(c, f)` for each element of an array of `shape` (`count`
// elements): its index in C order and in Fortran order, where the pickle
// stored it. The Fortran offset follows the C-order index as it counts, so
// no table of positions is made (8 bytes an element, sized from a shape
// that may not be backed by data).
template <class F>
void for_each_fortran_position(const std::vector<int64_t>& shape, uint64_t count, F&& f) {
  if (count == 0) return;
  // Fortran strides in elements: prefix products of the shape, each at most
  // `count` (no dimension is 0 here).
  std::vector<uint64_t> stride(shape.size(), 1);
  for (size_t k = 1; k < shape.size(); ++k) stride[k] = stride[k - 1] * static_cast<uint64_t>(shape[k - 1]);
  std::vector<int64_t> index(shape.size(), 0);
  uint64_t offset = 0;
  for (uint64_t c = 0; c < count; ++c) {
    f(c, offset);
    for (size_t k = shape.size(); k-- > 0;) {
      if (++index[k] < shape[k]) {
        offset += stride[k];
        break;
      }
      offset -= stride[k] * static_cast<uint64_t>(shape[k] - 1);
      index[k] = 0;
    }
  }
}

// The data of `count` elements of `dtype` must be exactly count x itemsize
// bytes (count is at most 2^40 and itemsize 8, so the product cannot wrap).
void check_data_bytes(PickleMachine& m, const std::string& raw, const Dtype& dtype, uint64_t count) {
  if (raw.size() != count * static_cast<uint64_t>(dtype.itemsize))
    m.fail("holds " + std::to_string(raw.size()) + " data bytes for " + std::to_string(count) + " elements of " +
           std::to_string(dtype.itemsize) + " bytes");
}

// Elements stored big endian, in native (little endian) order.
void to_native_order(std::vector<uint8_t>& bytes, const Dtype& dtype) {
  if (dtype.byte_order == '>' && dtype.itemsize > 1)
    swap_bytes(bytes.data(), bytes.size() / static_cast<size_t>(dtype.itemsize), dtype.itemsize);
}

// NumPy's own limit (NPY_MAXDIMS since NumPy 2; 32 before): a shape is
// small whatever the pickle, though one shape tuple may serve many arrays.
constexpr size_t kMaxDimensions = 64;

// The number of elements of a shape tuple, each product checked as it is
// formed: (2^32, 2^32) would wrap to 0 and pass a check on the result.
uint64_t element_count(PickleMachine& m, const Node& shape) {
  if (shape.items.size() > kMaxDimensions)
    m.fail("gives numpy.ndarray " + std::to_string(shape.items.size()) + " dimensions (NumPy allows 64)");
  uint64_t count = 1;
  for (const NodePtr& d : shape.items) {
    if (!is_value(*d, PickleValue::Kind::integer) || d->integer < 0) m.fail("gives numpy.ndarray a bad dimension");
    const auto n = static_cast<uint64_t>(d->integer);
    if (n != 0 && count > kMaxPickledArrayElements / n)
      m.fail("gives numpy.ndarray more than 2^40 elements");
    count *= n;
  }
  return count;
}

}  // namespace

NodePtr numpy_dtype(PickleMachine& m, const std::string& code) {
  NodePtr n = m.new_node(Node::Type::dtype);
  n->text = code;
  n->dtype.kind = code.empty() ? 0 : code[0];
  // Every code kpe reads is two characters; a longer one is never parsed (atoi of
  // a long run of digits would overflow).
  n->dtype.itemsize = code.size() > 1 && code.size() <= 3 ? std::atoi(code.c_str() + 1) : 0;
  n->dtype.byte_order = 0;  // set by BUILD
  const int size = n->dtype.itemsize;
  const bool known = (n->dtype.kind == 'f' && (size == 4 || size == 8)) ||
                     ((n->dtype.kind == 'i' || n->dtype.kind == 'u') &&
                      (size == 1 || size == 2 || size == 4 || size == 8)) ||
                     (n->dtype.kind == 'b' && size == 1) || (n->dtype.kind == 'O' && size == 8);
  if (!known) m.fail("uses numpy.dtype " + shown_text(code) + ", which kpe does not read");
  return n;
}

Dtype dtype_of(PickleMachine& m, const Node& n) {
  if (n.type != Node::Type::dtype) m.fail("gives an array or scalar something that is not a numpy.dtype");
  if (n.dtype.byte_order == 0) m.fail("uses numpy.dtype " + shown_text(n.text) + " without its state");
  return n.dtype;
}

NodePtr numpy_reconstruct(PickleMachine& m, const Node& callable, const std::vector<NodePtr>& a) {
  if (a.size() != 3 || a[0]->type != Node::Type::callable || a[0]->callable != Callable::ndarray)
    m.fail("calls " + callable.text + " for something other than numpy.ndarray");
  return m.new_node(Node::Type::array);
}

NodePtr numpy_scalar(PickleMachine& m, const Node& callable, const std::vector<NodePtr>& a) {
  if (a.size() != 2) m.fail("calls " + callable.text + " without (dtype, data)");
  const Dtype dtype = dtype_of(m, *a[0]);
  if (dtype.kind == 'O') return a[1];
  if (!is_value(*a[1], PickleValue::Kind::bytes)) m.fail("gives " + callable.text + " no bytes");
  check_data_bytes(m, a[1]->text, dtype, 1);
  PickledArray one;
  one.kind = dtype.kind;
  one.itemsize = dtype.itemsize;
  one.bytes.assign(a[1]->text.begin(), a[1]->text.end());
  to_native_order(one.bytes, dtype);
  auto n = m.value_node(dtype.kind == 'f'   ? PickleValue::Kind::real
                        : dtype.kind == 'b' ? PickleValue::Kind::boolean
                                            : PickleValue::Kind::integer);
  if (dtype.kind == 'f') n->real = one.to_doubles()[0];
  else if (dtype.kind == 'b') n->boolean = one.to_integers()[0] != 0;
  else n->integer = one.to_integers()[0];
  return n;
}

void build_dtype(PickleMachine& m, Node& dtype, const Node& state) {
  // (version, byte order, subarray, names, fields, elsize, alignment, flags[, metadata])
  if (!is_value(state, PickleValue::Kind::tuple) || state.items.size() < 5 ||
      !is_value(*state.items[1], PickleValue::Kind::string) || state.items[1]->text.size() != 1)
    m.fail("gives numpy.dtype a state that is not (version, byte order, ...)");
  for (int i = 2; i <= 4; ++i)
    if (!is_value(*state.items[i], PickleValue::Kind::none))
      m.fail("uses a structured or sub-array numpy.dtype, which kpe does not read");
  const char order = state.items[1]->text[0];
  if (order != '<' && order != '>' && order != '|' && order != '=')
    m.fail("gives numpy.dtype byte order " + shown_text(state.items[1]->text));
  dtype.dtype.byte_order = order == '=' ? '<' : order;
}

void build_array(PickleMachine& m, Node& array, const Node& state) {
  if (array.built) m.fail("sets the state of an array twice");
  // (version, shape, dtype, is_fortran, data), or the same without version.
  if (!is_value(state, PickleValue::Kind::tuple) || state.items.size() < 4 || state.items.size() > 5)
    m.fail("gives numpy.ndarray a state that is not (version, shape, dtype, fortran, data)");
  const size_t first = state.items.size() - 4;
  const Node& shape = *state.items[first];
  const Node& fortran = *state.items[first + 2];
  const Node& data = *state.items[first + 3];
  if (!is_value(shape, PickleValue::Kind::tuple)) m.fail("gives numpy.ndarray a shape that is not a tuple");
  const uint64_t count = element_count(m, shape);
  if (!is_value(fortran, PickleValue::Kind::boolean)) m.fail("gives numpy.ndarray a Fortran flag that is not a bool");
  array.dtype = dtype_of(m, *state.items[first + 1]);
  // The data is counted against the shape before anything is sized from it;
  // then the array costs its own copy of the data and no more.
  if (array.dtype.kind == 'O') {
    if (!is_value(data, PickleValue::Kind::list) || data.items.size() != count)
      m.fail("gives an object array of " + std::to_string(count) + " elements no list of as many");
    m.charge(count * sizeof(NodePtr));
  } else {
    if (!is_value(data, PickleValue::Kind::bytes)) m.fail("gives a numeric array no bytes");
    check_data_bytes(m, data.text, array.dtype, count);
    m.charge(count * static_cast<uint64_t>(array.dtype.itemsize));
  }
  for (const NodePtr& d : shape.items) array.shape.push_back(d->integer);
  const bool reorder = fortran.boolean && array.shape.size() > 1;
  if (array.dtype.kind == 'O') {
    if (!reorder) {
      array.objects = data.items;
    } else {
      array.objects.resize(count);
      for_each_fortran_position(array.shape, count, [&](uint64_t c, uint64_t f) { array.objects[c] = data.items[f]; });
    }
  } else if (!reorder) {
    array.bytes.assign(data.text.begin(), data.text.end());
    to_native_order(array.bytes, array.dtype);
  } else {
    const auto size = static_cast<size_t>(array.dtype.itemsize);
    array.bytes.resize(count * size);
    for_each_fortran_position(array.shape, count, [&](uint64_t c, uint64_t f) {
      std::memcpy(&array.bytes[c * size], data.text.data() + f * size, size);
    });
    to_native_order(array.bytes, array.dtype);
  }
  array.built = true;
}

}  // namespace pickle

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

}  // namespace kpe
