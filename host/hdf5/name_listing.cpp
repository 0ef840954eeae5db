#include "host/hdf5/name_listing.h"

#include <algorithm>

#include "engine/base/error.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

namespace kpe {

void for_each_sequence_name(const std::string& path, const std::function<void(const std::string&)>& each) {
  Hdf5Lock lock;
  // Read in slices, which take none of the strings a probe keeps.
  const H5Handle file = open_hdf5_file(path, /*keep_strings=*/false).file;
  if (!has_link(file.get(), "joints") && !has_link(file.get(), "kp"))
    throw InputError(path + ": neither a motion corpus nor a KP file (no /joints or /kp), so no sequence names");
  const hsize_t count = rank1_dataset_size(file.get(), "names", path);
  for (hsize_t first = 0; first < count; first += kNamesPerSlice) {
    const hsize_t slice = std::min<hsize_t>(kNamesPerSlice, count - first);
    for (const std::string& name : read_string_dataset_slice(file.get(), "names", first, slice, path)) each(name);
  }
}

}  // namespace kpe
