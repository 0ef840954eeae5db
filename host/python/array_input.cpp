#include "host/python/array_input.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "engine/base/error.h"
#include "engine/base/format_bytes.h"

namespace kpe::python {
namespace {

std::string dtype_name(const py::dtype& dtype) { return dtype.attr("name").cast<std::string>(); }

// The bytes this process can hold at most: the machine's memory, or the
// address space it is limited to when that is lower.
uint64_t memory_this_process_can_use() {
  uint64_t bytes = static_cast<uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    bytes = std::min<uint64_t>(bytes, limit.rlim_cur);
  return bytes;
}

// The bytes of memory the elements of `a` lie in (a broadcast view's are
// few), and whether it repeats elements (a stride of 0 over an axis longer
// than 1).
struct Footprint {
  uint64_t bytes = 0;
  bool broadcast = false;
};

Footprint footprint(const py::array& a) {
  Footprint f;
  if (a.size() == 0) return f;
  f.bytes = static_cast<uint64_t>(a.itemsize());
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (a.shape(d) > 1 && a.strides(d) == 0) f.broadcast = true;
    f.bytes += static_cast<uint64_t>(a.shape(d) - 1) * static_cast<uint64_t>(std::llabs(a.strides(d)));
  }
  return f;
}

// size x itemsize of `dtype`, saturated (a view may declare more than 2^64 bytes of float64).
uint64_t copy_bytes(const py::array& a, const py::dtype& dtype) {
  uint64_t bytes = 0;
  if (__builtin_mul_overflow(static_cast<uint64_t>(a.size()), static_cast<uint64_t>(dtype.itemsize()), &bytes))
    return std::numeric_limits<uint64_t>::max();
  return bytes;
}

// "NAME is a broadcast view of 12 bytes whose float32 copy would be 38 GiB"
// or "NAME needs a float32 copy of 38 GiB".
std::string copy_text(const py::array& a, const py::dtype& dtype, const std::string& name) {
  const Footprint held = footprint(a);
  const std::string copy = format_bytes(copy_bytes(a, dtype));
  if (held.broadcast)
    return name + " is a broadcast view of " + format_bytes(held.bytes) + " whose " + dtype_name(dtype) +
           " copy would be " + copy;
  return name + " needs a " + dtype_name(dtype) + " copy of " + copy;
}

// InputError "CONTEXT: COPY_TEXT, more than the 23 GiB of memory this
// process can use" for a copy of `bytes` beyond it.
void check_copy_fits(uint64_t bytes, const std::string& context, const std::string& copy_text) {
  const uint64_t limit = memory_this_process_can_use();
  if (bytes > limit)
    throw InputError(context + ": " + copy_text + ", more than the " + format_bytes(limit) +
                     " of memory this process can use");
}

}  // namespace

void throw_not_an_array(const std::string& context, const std::string& name, const py::dtype& dtype) {
  throw InputError(context + ": " + name + " must be an array of " + dtype_name(dtype) + " or convertible to one");
}

py::array converted_array(const py::handle& object, const py::dtype& dtype, const std::string& context,
                          const std::string& name) {
  using api = py::detail::npy_api;
  if (py::isinstance<py::array>(object)) {
    const auto a = py::reinterpret_borrow<py::array>(object);
    const int read_in_place = api::NPY_ARRAY_C_CONTIGUOUS_ | api::NPY_ARRAY_ALIGNED_;
    if (a.dtype().equal(dtype) && (a.flags() & read_in_place) == read_in_place) return a;
    check_copy_fits(copy_bytes(a, dtype), context, copy_text(a, dtype, name));
  }
  // What py::array_t::ensure does, keeping the error to tell a MemoryError
  // from a value NumPy cannot convert.
  PyObject* raw = api::get().PyArray_FromAny_(
      object.ptr(), py::dtype(dtype).release().ptr(), 0, 0,
      api::NPY_ARRAY_ENSUREARRAY_ | api::NPY_ARRAY_C_CONTIGUOUS_ | api::NPY_ARRAY_ALIGNED_ | api::NPY_ARRAY_FORCECAST_,
      nullptr);
  if (raw) return py::reinterpret_steal<py::array>(raw);
  const bool out_of_memory = PyErr_ExceptionMatches(PyExc_MemoryError);
  PyErr_Clear();
  if (!out_of_memory) throw_not_an_array(context, name, dtype);
  if (py::isinstance<py::array>(object))
    throw InputError(context + ": " + copy_text(py::reinterpret_borrow<py::array>(object), dtype, name) +
                     ", which does not fit in the memory left");
  throw InputError(context + ": " + name + ": its " + dtype_name(dtype) + " copy does not fit in the memory left");
}

py::array_t<float, py::array::c_style> new_float_array(const std::vector<py::ssize_t>& shape, const std::string& context,
                                                       const std::string& name) {
  uint64_t bytes = sizeof(float);
  for (py::ssize_t d : shape)
    if (__builtin_mul_overflow(bytes, static_cast<uint64_t>(d), &bytes)) bytes = std::numeric_limits<uint64_t>::max();
  const std::string copy = name + " needs a float32 copy of " + format_bytes(bytes);
  check_copy_fits(bytes, context, copy);
  try {
    return py::array_t<float, py::array::c_style>(shape);
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_MemoryError)) throw;
    throw InputError(context + ": " + copy + ", which does not fit in the memory left");
  }
}

py::array_t<int64_t, py::array::c_style> as_index_array(const py::handle& object, const std::string& context,
                                                        const std::string& name) {
  // A list or tuple gets the dtype NumPy infers for it ([0, 30.5] is float64).
  const py::array any = py::array::ensure(object);
  if (!any) throw_not_an_array(context, name, py::dtype::of<int64_t>());
  const char kind = any.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError(context + ": " + name + " must be integers, not " + dtype_name(any.dtype()));
  return as_array<int64_t>(any, context, name);
}

}  // namespace kpe::python
