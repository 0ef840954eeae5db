#include "host/decode/decode_output.h"

#include "host/hdf5/h5.h"

namespace kpe {

struct DecodeOutputFile::Impl {
  std::string path;  // the output's name in errors
  int output_dim = 0;
  H5Handle file, out, kp;
};

namespace {

H5Handle create_matrix(hid_t file, const char* name, hid_t type, int64_t rows, int columns,
                       const std::string& path) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  const H5Handle space = checked_h5(H5Screate_simple(2, dims, nullptr), path, "cannot create a dataspace");
  return checked_h5(H5Dcreate2(file, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                    std::string("cannot create /") + name);
}

void write_block(hid_t dataset, hid_t mem_type, int64_t first_row, int64_t rows, int columns, const void* data,
                 const std::string& path) {
  const H5Handle file_space(H5Dget_space(dataset));
  const hsize_t start[2] = {static_cast<hsize_t>(first_row), 0};
  const hsize_t size[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr);
  const H5Handle mem_space = checked_h5(H5Screate_simple(2, size, nullptr), path, "cannot create a dataspace");
  check_h5(H5Dwrite(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data), path,
           "cannot write decoded rows");
}

}  // namespace

DecodeOutputFile::DecodeOutputFile(const std::string& path, const std::string& output, int64_t total_frames,
                                   int output_dim, bool has_kp)
    : impl_(std::make_unique<Impl>()) {
  Hdf5Lock lock;
  impl_->path = output;
  impl_->output_dim = output_dim;
  impl_->file = create_hdf5_file(path, output);
  impl_->out = create_matrix(impl_->file.get(), "out", H5T_IEEE_F32LE, total_frames, output_dim, output);
  if (has_kp) impl_->kp = create_matrix(impl_->file.get(), "kp", H5T_STD_I8LE, total_frames, output_dim, output);
}

DecodeOutputFile::~DecodeOutputFile() {
  Hdf5Lock lock;
  impl_.reset();
}

void DecodeOutputFile::write_rows(int64_t first_row, int64_t rows, std::span<const float> values,
                                  std::span<const int8_t> classes) {
  if (rows == 0) return;
  Hdf5Lock lock;
  write_block(impl_->out.get(), H5T_NATIVE_FLOAT, first_row, rows, impl_->output_dim, values.data(), impl_->path);
  if (impl_->kp && !classes.empty())
    write_block(impl_->kp.get(), H5T_NATIVE_INT8, first_row, rows, impl_->output_dim, classes.data(), impl_->path);
}

void DecodeOutputFile::finish(std::span<const int64_t> offsets, std::span<const std::string> names,
                              const DecodeOutputInfo& info) {
  Hdf5Lock lock;
  const hid_t f = impl_->file.get();
  const std::string& path = impl_->path;
  write_vector_dataset(f, "offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, offsets.data(), offsets.size(), path);
  write_string_dataset(f, "names", names, path);
  write_string_attribute(f, "device", info.device, path);
  write_string_attribute(f, "architecture", info.architecture, path);
  write_string_attribute(f, "output", info.output_kind, path);
  write_string_attribute(f, "weights", info.weights, path);
  write_string_attribute(f, "latents", info.latents, path);
  write_string_attribute(f, "engine_version", KPE_VERSION, path);
  if (info.has_kp) write_double_attribute(f, "threshold", info.threshold, path);
  impl_->out.reset();
  impl_->kp.reset();
  check_h5(H5Fflush(f, H5F_SCOPE_GLOBAL), path, "cannot flush the output");
  impl_->file.reset();
}

}  // namespace kpe
