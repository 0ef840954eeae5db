// HDF5 pieces the model files (weights, latents, features, outputs) need
// beyond host/hdf5/h5.h: float32 arrays of any rank, row blocks of matrices.
// The caller holds the HDF5 lock.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/decode/decoder_weights.h"
#include "host/hdf5/h5.h"

namespace kpe {

// The shape of an integer or floating-point dataset, read without its values
// (InputError naming "/PATH" when it is missing or not numeric), so that
// callers check it before a read sized by it.
std::vector<int64_t> float_array_shape(hid_t loc, const std::string& name, const std::string& context);
// What a weights or latents tensor may inflate to from the bytes the file
// stores for it: 64 times, plus 1 MiB (a small tensor of zeros or of the
// fill value stays readable).
inline constexpr uint64_t kMaxTensorInflation = 64;
inline constexpr uint64_t kTensorInflationSlack = uint64_t{1} << 20;

// A whole integer or floating-point dataset as float32 with its shape
// (InputError naming "/PATH" when it is missing or not numeric, when the
// file does not store the values its shape declares (see stored_values.h),
// or when they inflate past kMaxTensorInflation times what it stores).
decode::Tensor read_float_array(hid_t loc, const std::string& name, const std::string& context);
// A contiguous float32 dataset of `shape` (OutputError on failure).
void write_float_array(hid_t loc, const std::string& name, const std::vector<int64_t>& shape, const float* data,
                       const std::string& context);

// Row blocks of a two-dimensional dataset [rows, columns] (outputs written
// batch by batch, inputs read batch by batch). Errors name `context`:
// OutputError for the writers, InputError for the reader.
H5Handle create_matrix_dataset(hid_t loc, const char* name, hid_t file_type, int64_t rows, int64_t columns,
                               const std::string& context);
void write_matrix_rows(hid_t dataset, hid_t mem_type, int64_t first_row, int64_t rows, int64_t columns,
                       const void* data, const std::string& context);
void read_matrix_rows(hid_t dataset, hid_t mem_type, int64_t first_row, int64_t rows, int64_t columns, void* data,
                      const std::string& context, const std::string& item);

}  // namespace kpe
