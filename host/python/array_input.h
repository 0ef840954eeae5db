// Arrays handed over from Python. An array is read in place when its dtype
// and layout allow, else converted into a C-contiguous copy; the copy is
// sized before it is made, because what an array declares need not be what
// it holds (np.broadcast_to of 12 bytes can declare 40 GB). Indices
// (offsets, lengths, labels) must have an integer dtype: converting a float
// would truncate it silently.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

namespace kpe::python {

namespace py = pybind11;

// InputError "CONTEXT: NAME must be an array of DTYPE or convertible to one".
[[noreturn]] void throw_not_an_array(const std::string& context, const std::string& name, const py::dtype& dtype);

// `object` as a C-contiguous, aligned array of `dtype`: itself when it is
// one, else a converted copy. Before a copy is made its size is checked
// against what this process can hold (the machine's memory, or a lower
// RLIMIT_AS): InputError "CONTEXT: NAME is a broadcast view of 12 bytes
// whose float32 copy would be 38 GiB, more than the 23 GiB of memory this
// process can use"; a copy that malloc then refuses is the same line
// ending "which does not fit in the memory left"; InputError "CONTEXT: NAME
// must be an array of DTYPE or convertible to one" for anything else.
py::array converted_array(const py::handle& object, const py::dtype& dtype, const std::string& context,
                          const std::string& name);

// converted_array as an array_t<T>.
template <typename T>
py::array_t<T, py::array::c_style> as_array(const py::handle& object, const std::string& context,
                                            const std::string& name) {
  return py::reinterpret_steal<py::array_t<T, py::array::c_style>>(
      converted_array(object, py::dtype::of<T>(), context, name).release());
}

// A new C-contiguous float32 array of `shape` that the engine fills (a list
// concatenated, a padded batch gathered): InputError "CONTEXT: NAME needs a
// float32 copy of 38 GiB, more than the 23 GiB of memory this process can
// use" before it is made, "..., which does not fit in the memory left" when
// NumPy cannot allocate it.
py::array_t<float, py::array::c_style> new_float_array(const std::vector<py::ssize_t>& shape, const std::string& context,
                                                       const std::string& name);

// as_array<int64_t> of an array (or sequence) whose dtype is an integer
// one; InputError "CONTEXT: NAME must be integers, not float64" for any
// other (a float's fraction would be dropped, a bool read as 0 and 1).
py::array_t<int64_t, py::array::c_style> as_index_array(const py::handle& object, const std::string& context,
                                                        const std::string& name);

}  // namespace kpe::python
