#include "host/decode/latents_file.h"

#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

namespace kpe {
namespace {

// Every dataset's shape against /z's and the decoder's before any is read,
// so that a declared shape costs nothing: /z [N, d_model], the others [N].
void check_shapes(hid_t file, const std::string& path, const decode::DecoderConfig& config) {
  const std::vector<int64_t> z = float_array_shape(file, "z", path);
  if (z.size() != 2) throw InputError(path + ": /z must be two-dimensional [N, d_model]");
  decode::check_latent_width(z[1], config, path);
  for (const char* name : {"lengths", "names", "y"}) {
    if (!has_link(file, name)) continue;
    const H5Handle dataset = checked_h5(H5Dopen2(file, name, H5P_DEFAULT), path,
                                        std::string("cannot open dataset '/") + name + "'", ErrorCategory::input);
    const std::vector<hsize_t> shape = dataset_shape(dataset.get());
    if (shape.size() != 1 || static_cast<int64_t>(shape[0]) != z[0])
      throw InputError(path + ": /" + name + " must have shape [" + std::to_string(z[0]) +
                       "], one entry per row of /z");
  }
}

}  // namespace

decode::Latents read_latents(const std::string& path, const decode::DecoderConfig& config) {
  Hdf5Lock lock;
  Hdf5Input input = open_hdf5_file(path);
  const H5Handle& file = input.file;
  check_shapes(file.get(), path, config);
  decode::Latents latents;
  decode::Tensor z = read_float_array(file.get(), "z", path);
  latents.width = static_cast<int>(z.shape[1]);
  latents.z = std::move(z.values);
  latents.lengths = read_int64_dataset(file.get(), "lengths", path);
  if (has_link(file.get(), "names")) latents.names = read_string_dataset(file.get(), "names", path, &input.inventory);
  if (has_link(file.get(), "y")) latents.labels = read_int64_dataset(file.get(), "y", path);
  decode::check_latents(latents, config, path);
  if (latents.names.empty())
    for (int64_t s = 0; s < latents.count(); ++s) latents.names.push_back(std::to_string(s));
  return latents;
}

void write_latents(const std::string& path, const decode::Latents& latents) {
  Hdf5Lock lock;
  const H5Handle file = checked_h5(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), path,
                                   "cannot create the file");
  write_float_array(file.get(), "z", {latents.count(), latents.width}, latents.z.data(), path);
  write_vector_dataset(file.get(), "lengths", H5T_STD_I64LE, H5T_NATIVE_INT64, latents.lengths.data(),
                       latents.lengths.size(), path);
  if (!latents.names.empty()) write_string_dataset(file.get(), "names", latents.names, path);
  if (!latents.labels.empty())
    write_vector_dataset(file.get(), "y", H5T_STD_I64LE, H5T_NATIVE_INT64, latents.labels.data(),
                         latents.labels.size(), path);
}

}  // namespace kpe
