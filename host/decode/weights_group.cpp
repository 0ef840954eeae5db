#include "host/decode/weights_group.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "engine/base/shown_text.h"
#include "host/decode/h5_arrays.h"

namespace kpe {

WeightsGroupReader::WeightsGroupReader(const std::string& path, const char* part,
                                       std::initializer_list<const char*> attributes)
    : path_(path), part_(part), input_(open_hdf5_file(path)) {
  if (!has_link(input_.file.get(), part_)) throw InputError(path + ": missing group /" + part_ + " (not a weights file)");
  group_ = checked_h5(H5Gopen2(input_.file.get(), part, H5P_DEFAULT), path, "cannot open /" + part_, ErrorCategory::input);
  auto is = [](const std::string& name) { return [&name](const char* a) { return name == a; }; };
  for (const std::string& name : attribute_names(group_.get()))
    if (std::none_of(attributes.begin(), attributes.end(), is(name)) &&
        std::none_of(std::begin(kTransformerAttributes), std::end(kTransformerAttributes), is(name)))
      throw InputError(path + ": unknown " + part_ + " attribute " + shown_text(name));
}

void WeightsGroupReader::require(const char* name) const {
  if (!has_attribute(group_.get(), name))
    throw InputError(path_ + ": " + part_ + " attribute " + name + " is missing");
}

int WeightsGroupReader::integer(const char* name) const {
  const double v = number(name);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw InputError(path_ + ": " + part_ + " attribute " + name + " is not an integer");
  return static_cast<int>(v);
}

bool WeightsGroupReader::flag(const char* name) const {
  const int v = integer(name);
  if (v != 0 && v != 1)
    throw InputError(path_ + ": " + part_ + " attribute " + name + " is " + std::to_string(v) + ", not 0 or 1");
  return v == 1;
}

double WeightsGroupReader::number(const char* name) const {
  require(name);
  return read_number_attribute(group_.get(), name, path_);
}

std::string WeightsGroupReader::text(const char* name) const {
  require(name);
  return read_string_attribute(group_.get(), name, path_, &input_.inventory);
}

std::optional<std::string> WeightsGroupReader::optional_text(const char* name) const {
  return read_optional_string_attribute(group_.get(), name, path_, &input_.inventory);
}

void WeightsGroupReader::read_tensors(std::map<std::string, decode::Tensor>& tensors,
                                      const std::function<void()>& check_shapes) const {
  const std::string context = path_ + ": /" + part_;
  tensors.clear();
  for (const std::string& name : member_names(group_.get()))
    tensors[name].shape = float_array_shape(group_.get(), name, context);
  check_shapes();
  for (auto& [name, tensor] : tensors) tensor = read_float_array(group_.get(), name, context);
}

WeightsGroupWriter::WeightsGroupWriter(const std::string& path, const char* part, bool append) : path_(path) {
  file_ = append ? checked_h5(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), path, "cannot open the file")
                 : checked_h5(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), path,
                              "cannot create the file");
  group_ = checked_h5(H5Gcreate2(file_.get(), part, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                      std::string("cannot create /") + part);
}

WeightsGroupWriter::~WeightsGroupWriter() = default;

void WeightsGroupWriter::tensors(const std::map<std::string, decode::Tensor>& tensors) {
  for (const auto& [name, tensor] : tensors)
    write_float_array(group_.get(), name, tensor.shape, tensor.values.data(), path_);
}

void WeightsGroupWriter::number(const char* name, double value) {
  write_double_attribute(group_.get(), name, value, path_);
}

void WeightsGroupWriter::text(const char* name, const std::string& value) {
  write_string_attribute(group_.get(), name, value, path_);
}

}  // namespace kpe
