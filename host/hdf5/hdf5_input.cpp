#include "host/hdf5/hdf5_input.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "engine/base/error.h"
#include "engine/import/motion_file_extensions.h"
#include "engine/io/regular_file.h"
#include "host/hdf5/contained_call.h"
#include "host/hdf5/metadata_probe.h"

namespace kpe {

Hdf5Input open_hdf5_file(const std::string& path, bool keep_strings) {
  check_regular_file(path);
  if (access(path.c_str(), R_OK) != 0)
    throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 < 0) throw InputError(path + ": cannot read (" + hdf5_error_detail() + ")");
  // A motion file where a corpus belongs is a newcomer's first step, not damage.
  const std::string import_hint = " but a motion file: `kpe import " + path + " -o CORPUS.h5` makes a motion corpus of it";
  if (is_hdf5 == 0) throw InputError(path + ": not an HDF5 file" + (has_motion_file_extension(path) ? import_hint : ""));
  struct stat before;
  if (::stat(path.c_str(), &before) != 0) throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  // Metadata needs grow with the file (its strings, chunk indexes): a damaged one is stopped near that scale.
  const ContainmentLimits limits{.extra_bytes = std::min(ContainmentLimits{}.extra_bytes,
                                                         (size_t{128} << 20) + 16 * static_cast<size_t>(before.st_size))};
  Hdf5Input input{{}, probe_hdf5_metadata(path, limits, keep_strings)};
  input.file = checked_h5(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path,
                          "cannot open the HDF5 file, it is truncated or damaged", ErrorCategory::input);
  input.inventory.bind(input.file.get(), before);
  return input;
}

}  // namespace kpe
