#include "host/encode/encode_output.h"

#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"

namespace kpe {

struct EncodeOutputFile::Impl {
  std::string path;  // the output's name in errors
  int d_model = 0;
  H5Handle file, mu, logvar;
};

EncodeOutputFile::EncodeOutputFile(const std::string& path, const std::string& output, int64_t sequences,
                                   int d_model, bool has_logvar)
    : impl_(std::make_unique<Impl>()) {
  Hdf5Lock lock;
  impl_->path = output;
  impl_->d_model = d_model;
  impl_->file = create_hdf5_file(path, output);
  impl_->mu = create_matrix_dataset(impl_->file.get(), "mu", H5T_IEEE_F32LE, sequences, d_model, output);
  if (has_logvar)
    impl_->logvar = create_matrix_dataset(impl_->file.get(), "logvar", H5T_IEEE_F32LE, sequences, d_model, output);
}

EncodeOutputFile::~EncodeOutputFile() {
  Hdf5Lock lock;
  impl_.reset();
}

void EncodeOutputFile::write_rows(int64_t first, int64_t count, std::span<const float> mu,
                                  std::span<const float> logvar) {
  Hdf5Lock lock;
  write_matrix_rows(impl_->mu.get(), H5T_NATIVE_FLOAT, first, count, impl_->d_model, mu.data(), impl_->path);
  if (impl_->logvar)
    write_matrix_rows(impl_->logvar.get(), H5T_NATIVE_FLOAT, first, count, impl_->d_model, logvar.data(),
                      impl_->path);
}

void EncodeOutputFile::finish(std::span<const int64_t> lengths, std::span<const std::string> names,
                              std::span<const int64_t> labels, const EncodeOutputInfo& info) {
  Hdf5Lock lock;
  const hid_t f = impl_->file.get();
  const std::string& path = impl_->path;
  // The latents `kpe decode` reads are the posterior means.
  check_h5(H5Lcreate_hard(f, "mu", f, "z", H5P_DEFAULT, H5P_DEFAULT), path, "cannot link /z to /mu");
  write_vector_dataset(f, "lengths", H5T_STD_I64LE, H5T_NATIVE_INT64, lengths.data(), lengths.size(), path);
  write_string_dataset(f, "names", names, path);
  if (!labels.empty()) write_vector_dataset(f, "y", H5T_STD_I64LE, H5T_NATIVE_INT64, labels.data(), labels.size(), path);
  write_string_attribute(f, "device", info.device, path);
  write_string_attribute(f, "architecture", info.architecture, path);
  write_string_attribute(f, "input_kind", info.input_kind, path);
  write_string_attribute(f, "weights", info.weights, path);
  write_string_attribute(f, "features", info.features, path);
  write_string_attribute(f, "engine_version", KPE_VERSION, path);
  impl_->mu.reset();
  impl_->logvar.reset();
  check_h5(H5Fflush(f, H5F_SCOPE_GLOBAL), path, "cannot flush the output");
  impl_->file.reset();
}

}  // namespace kpe
