#include "engine/import/named_arrays.h"

#include <optional>

#include "engine/base/checked_size.h"
#include "engine/base/error.h"

namespace kpe {

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i)
    s += (i ? ", " : "") + (shape[i] < 0 ? std::string("any") : std::to_string(shape[i]));
  return s + "]";
}

const Array& require_array(const NamedArrays& arrays, std::string_view name, const std::string& source) {
  const auto it = arrays.find(name);
  if (it == arrays.end()) throw InputError(source + ": no array '" + std::string(name) + "'");
  // A product that overflows cannot be the values held: refused as a mismatch.
  const std::vector<uint64_t> extents(it->second.shape.begin(), it->second.shape.end());
  const std::optional<uint64_t> count = checked_product(extents);
  if (!count || *count != it->second.data.size())
    throw InputError(source + ": array '" + std::string(name) + "' of shape " +
                     shape_text(it->second.shape) + " holds " + std::to_string(it->second.data.size()) +
                     " values");
  return it->second;
}

const Array& require_shape(const NamedArrays& arrays, std::string_view name,
                           const std::vector<int64_t>& expected, const std::string& source) {
  const Array& a = require_array(arrays, name, source);
  bool fits = a.shape.size() == expected.size();
  for (size_t i = 0; fits && i < expected.size(); ++i) fits = expected[i] < 0 || expected[i] == a.shape[i];
  if (!fits)
    throw InputError(source + ": array '" + std::string(name) + "' has shape " + shape_text(a.shape) +
                     ", expected " + shape_text(expected));
  return a;
}

double require_scalar(const NamedArrays& arrays, std::string_view name, const std::string& source) {
  const Array& a = require_array(arrays, name, source);
  if (a.data.size() != 1 || a.shape.size() > 1)
    throw InputError(source + ": array '" + std::string(name) + "' has shape " + shape_text(a.shape) +
                     ", expected one number");
  return a.data[0];
}

}  // namespace kpe
