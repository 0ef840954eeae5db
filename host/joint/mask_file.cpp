#include "host/joint/mask_file.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

namespace kpe {

void check_some_frame_known(std::span<const uint8_t> masked, std::span<const int64_t> offsets,
                            std::span<const std::string> names, const std::string& context) {
  for (size_t s = 0; s + 1 < offsets.size(); ++s) {
    bool known = false;
    for (int64_t i = offsets[s]; i < offsets[s + 1] && !known; ++i) known = !masked[i];
    if (!known)
      throw InputError(context + ": sequence " + shown_text(names[s]) +
                       " has every frame masked (nothing to interpolate from)");
  }
}

std::vector<uint8_t> read_mask_file(const std::string& path, std::span<const int64_t> offsets,
                                    std::span<const std::string> names, const std::string& corpus) {
  std::vector<int64_t> values;
  {
    Hdf5Lock lock;
    Hdf5Input input = open_hdf5_file(path);
    const H5Handle& file = input.file;
    if (!has_link(file.get(), "mask"))
      throw InputError(path + ": missing dataset '/mask' (1 for each masked frame of the corpus, 0 for a known one)");
    const hsize_t frames = rank1_dataset_size(file.get(), "mask", path);
    if (static_cast<int64_t>(frames) != offsets.back())
      throw InputError(path + ": dataset '/mask' has " + std::to_string(frames) + " entries, but " + corpus +
                       " has " + std::to_string(offsets.back()) + " frames");
    values = read_int64_dataset(file.get(), "mask", path);
    if (has_link(file.get(), "names")) {
      const std::vector<std::string> mask_names = read_string_dataset(file.get(), "names", path, &input.inventory);
      if (mask_names.size() != names.size())
        throw InputError(path + ": dataset '/names' has " + std::to_string(mask_names.size()) + " names, but " +
                         corpus + " has " + std::to_string(names.size()) + " sequences");
      for (size_t s = 0; s < names.size(); ++s)
        if (mask_names[s] != names[s])
          throw InputError(path + ": dataset '/names' entry " + std::to_string(s) + " is " +
                           shown_text(mask_names[s]) + ", but sequence " + std::to_string(s) + " of " + corpus +
                           " is " + shown_text(names[s]));
    }
  }
  std::vector<uint8_t> masked(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i] != 0 && values[i] != 1)
      throw InputError(path + ": dataset '/mask' entry " + std::to_string(i) + " is " + std::to_string(values[i]) +
                       ", not 0 (known) or 1 (masked)");
    masked[i] = static_cast<uint8_t>(values[i]);
  }
  check_some_frame_known(masked, offsets, names, path);
  return masked;
}

}  // namespace kpe
