#include "host/decode/h5_arrays.h"

#include "engine/base/format_bytes.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/stored_values.h"

namespace kpe {
namespace {

H5Handle open_number_dataset(hid_t loc, const std::string& name, const std::string& context) {
  if (!has_link(loc, name)) throw InputError(context + ": missing dataset '" + name + "'");
  H5Handle dataset = checked_h5(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), context,
                                "cannot open dataset '" + name + "'", ErrorCategory::input);
  const H5Handle type(H5Dget_type(dataset.get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    throw InputError(context + ": dataset '" + name + "' must hold numbers, not " + type_description(type.get()));
  return dataset;
}

std::vector<int64_t> shape_of(hid_t dataset) {
  std::vector<int64_t> shape;
  for (hsize_t s : dataset_shape(dataset)) shape.push_back(static_cast<int64_t>(s));
  return shape;
}

}  // namespace

std::vector<int64_t> float_array_shape(hid_t loc, const std::string& name, const std::string& context) {
  return shape_of(open_number_dataset(loc, name, context).get());
}

decode::Tensor read_float_array(hid_t loc, const std::string& name, const std::string& context) {
  const H5Handle dataset = open_number_dataset(loc, name, context);
  decode::Tensor t;
  t.shape = shape_of(dataset.get());
  const int64_t count = stored_value_count(dataset.get(), sizeof(float), context, "dataset '" + name + "'");
  // Trained weights and latents are close to incompressible (float32 noise
  // deflates by about 1.1x), so a tensor that inflates far beyond what the
  // file stores for it is a compression bomb: a megabyte of gzip chunks
  // would otherwise cost hundreds of megabytes here.
  const uint64_t bytes = static_cast<uint64_t>(count) * sizeof(float);
  const uint64_t stored = H5Dget_storage_size(dataset.get());
  if (bytes > kMaxTensorInflation * stored + kTensorInflationSlack)
    throw InputError(context + ": dataset '" + name + "' inflates to " + format_bytes(bytes) + " from " +
                     format_bytes(stored) + " stored, more than the " + std::to_string(kMaxTensorInflation) +
                     " times (plus " + format_bytes(kTensorInflationSlack) + ") a weights or latents tensor may");
  t.values.resize(static_cast<size_t>(count));
  if (!t.values.empty())
    check_h5(H5Dread(dataset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.values.data()), context,
             "cannot read dataset '" + name + "'", ErrorCategory::input);
  return t;
}

void write_float_array(hid_t loc, const std::string& name, const std::vector<int64_t>& shape, const float* data,
                       const std::string& context) {
  const std::vector<hsize_t> dims(shape.begin(), shape.end());
  const H5Handle space = checked_h5(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), context,
                                    "cannot create the dataspace of '" + name + "'");
  const H5Handle dataset = checked_h5(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                                                 H5P_DEFAULT, H5P_DEFAULT),
                                      context, "cannot create dataset '" + name + "'");
  check_h5(H5Dwrite(dataset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), context,
           "cannot write dataset '" + name + "'");
}

namespace {

// The hyperslab of rows first_row .. first_row + rows - 1 of `dataset` and a
// memory space of their size.
std::pair<H5Handle, H5Handle> row_block(hid_t dataset, int64_t first_row, int64_t rows, int64_t columns,
                                        const std::string& context, ErrorCategory category) {
  H5Handle file_space = checked_h5(H5Dget_space(dataset), context, "cannot get a dataspace", category);
  const hsize_t start[2] = {static_cast<hsize_t>(first_row), 0};
  const hsize_t size[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  check_h5(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr), context,
           "cannot select rows", category);
  H5Handle mem_space = checked_h5(H5Screate_simple(2, size, nullptr), context, "cannot create a dataspace", category);
  return {std::move(file_space), std::move(mem_space)};
}

}  // namespace

H5Handle create_matrix_dataset(hid_t loc, const char* name, hid_t file_type, int64_t rows, int64_t columns,
                               const std::string& context) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  const H5Handle space = checked_h5(H5Screate_simple(2, dims, nullptr), context, "cannot create a dataspace");
  return checked_h5(H5Dcreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), context,
                    std::string("cannot create /") + name);
}

void write_matrix_rows(hid_t dataset, hid_t mem_type, int64_t first_row, int64_t rows, int64_t columns,
                       const void* data, const std::string& context) {
  if (rows == 0) return;
  const auto [file_space, mem_space] = row_block(dataset, first_row, rows, columns, context, ErrorCategory::output);
  check_h5(H5Dwrite(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data), context,
           "cannot write rows");
}

void read_matrix_rows(hid_t dataset, hid_t mem_type, int64_t first_row, int64_t rows, int64_t columns, void* data,
                      const std::string& context, const std::string& item) {
  if (rows == 0) return;
  const auto [file_space, mem_space] = row_block(dataset, first_row, rows, columns, context, ErrorCategory::input);
  check_h5(H5Dread(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data), context,
           "cannot read rows of " + item, ErrorCategory::input);
}

}  // namespace kpe
