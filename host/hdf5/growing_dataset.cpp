#include "host/hdf5/growing_dataset.h"

#include <vector>

#include "host/hdf5/h5.h"

namespace kpe {
namespace {

// Values per chunk: small tables stay small, long ones need few chunks.
constexpr hsize_t kChunkValues = 1024;

H5Handle vlen_utf8_type() {
  H5Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

H5Handle open_or_create(hid_t loc, const std::string& name, hid_t file_type, const std::string& context) {
  if (has_link(loc, name))
    return checked_h5(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), context, "cannot open dataset '/" + name + "'");
  const hsize_t dims = 0, max_dims = H5S_UNLIMITED;
  const H5Handle space(H5Screate_simple(1, &dims, &max_dims));
  const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), 1, &kChunkValues);
  return checked_h5(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                    context, "cannot create dataset '/" + name + "'");
}

}  // namespace

void grow_vector_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                         const void* data, hsize_t from, hsize_t count, const std::string& context) {
  const H5Handle dataset = open_or_create(loc, name, file_type, context);
  check_h5(H5Dset_extent(dataset.get(), &count), context, "cannot resize dataset '/" + name + "'");
  if (from >= count) return;
  const hsize_t added = count - from;
  const H5Handle file_space(H5Dget_space(dataset.get()));
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &from, nullptr, &added, nullptr);
  const H5Handle mem_space(H5Screate_simple(1, &count, nullptr));
  H5Sselect_hyperslab(mem_space.get(), H5S_SELECT_SET, &from, nullptr, &added, nullptr);
  check_h5(H5Dwrite(dataset.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data), context,
           "cannot write dataset '/" + name + "'");
}

void grow_string_dataset(hid_t loc, const std::string& name, std::span<const std::string> values,
                         hsize_t from, const std::string& context) {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& v : values) pointers.push_back(v.c_str());
  const H5Handle type = vlen_utf8_type();
  grow_vector_dataset(loc, name, type.get(), type.get(), pointers.data(), from, pointers.size(), context);
}

}  // namespace kpe
