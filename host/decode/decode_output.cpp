#include "host/decode/decode_output.h"

#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"

namespace kpe {

struct DecodeOutputFile::Impl {
  std::string path;  // the output's name in errors
  int output_dim = 0;
  H5Handle file, out, kp;
};

DecodeOutputFile::DecodeOutputFile(const std::string& path, const std::string& output, int64_t total_frames,
                                   int output_dim, bool has_kp)
    : impl_(std::make_unique<Impl>()) {
  Hdf5Lock lock;
  impl_->path = output;
  impl_->output_dim = output_dim;
  impl_->file = create_hdf5_file(path, output);
  impl_->out = create_matrix_dataset(impl_->file.get(), "out", H5T_IEEE_F32LE, total_frames, output_dim, output);
  if (has_kp) impl_->kp = create_matrix_dataset(impl_->file.get(), "kp", H5T_STD_I8LE, total_frames, output_dim, output);
}

DecodeOutputFile::~DecodeOutputFile() {
  Hdf5Lock lock;
  impl_.reset();
}

void DecodeOutputFile::write_rows(int64_t first_row, int64_t rows, std::span<const float> values,
                                  std::span<const int8_t> classes) {
  if (rows == 0) return;
  Hdf5Lock lock;
  write_matrix_rows(impl_->out.get(), H5T_NATIVE_FLOAT, first_row, rows, impl_->output_dim, values.data(),
                    impl_->path);
  if (impl_->kp && !classes.empty())
    write_matrix_rows(impl_->kp.get(), H5T_NATIVE_INT8, first_row, rows, impl_->output_dim, classes.data(),
                      impl_->path);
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
