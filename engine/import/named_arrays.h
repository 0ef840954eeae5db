// The arrays of one parameter file (.npz of a body model or of a motion), by
// name, already parsed and widened to double. Every importer that reads
// them checks names and shapes through these helpers, so their errors read
// the same: "<file>: array '<name>' ...".
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kpe {

struct Array {
  std::vector<int64_t> shape;  // {} for a scalar
  std::vector<double> data;    // C order
};

using NamedArrays = std::map<std::string, Array, std::less<>>;

// "[52, 3]"
std::string shape_text(const std::vector<int64_t>& shape);

// The array, or an InputError naming `source` and `name`.
const Array& require_array(const NamedArrays& arrays, std::string_view name, const std::string& source);

// The array with `rank` dimensions where each expected extent is either the
// value or -1 (any); an InputError naming the file, the array, the shape
// found and the shape expected otherwise.
const Array& require_shape(const NamedArrays& arrays, std::string_view name,
                           const std::vector<int64_t>& expected, const std::string& source);

// A one-element array (shape [] or [1]) as a number.
double require_scalar(const NamedArrays& arrays, std::string_view name, const std::string& source);

}  // namespace kpe
