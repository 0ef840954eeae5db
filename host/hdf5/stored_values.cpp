#include "host/hdf5/stored_values.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "engine/base/checked_size.h"
#include "engine/base/error.h"
#include "host/hdf5/h5.h"

namespace kpe {
namespace {

// Values a whole read may take beyond what the file stores: an unwritten
// chunk at the end of a dataset grown by a run that was killed (the partial
// file of an interrupted import) reads as the fill value and costs little.
constexpr int64_t kMaxUnstoredValues = int64_t{1} << 20;

// Values the file holds for `dataset`, at most: a chunked dataset's written
// chunks each cover a chunk of the shape (those at its edges less); its
// other values were never written and read as the fill value.
int64_t values_stored(hid_t dataset, int64_t declared) {
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  const H5Handle type(H5Dget_type(dataset));
  switch (H5Pget_layout(dcpl.get())) {
    case H5D_COMPACT: return declared;
    case H5D_CONTIGUOUS: {
      const uint64_t size = H5Tget_size(type.get());
      return size == 0 ? 0 : static_cast<int64_t>(H5Dget_storage_size(dataset) / size);
    }
    case H5D_CHUNKED: {
      std::vector<hsize_t> chunk(dataset_shape(dataset).size());
      hsize_t chunks = 0;
      const H5Handle space(H5Dget_space(dataset));
      if (chunk.empty() || H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0 ||
          H5Dget_num_chunks(dataset, space.get(), &chunks) < 0) {
        H5Eclear2(H5E_DEFAULT);
        return 0;
      }
      const int64_t per_chunk = checked_value_count(chunk, 1);
      if (per_chunk < 0 || (per_chunk > 0 && chunks > static_cast<hsize_t>(declared / per_chunk + 1)))
        return declared;
      return static_cast<int64_t>(chunks) * per_chunk;
    }
    default: return 0;
  }
}

}  // namespace

int64_t checked_value_count(std::span<const hsize_t> dims, uint64_t bytes_per_value) {
  std::vector<uint64_t> factors(dims.begin(), dims.end());
  factors.push_back(std::max<uint64_t>(bytes_per_value, 1));
  const std::optional<uint64_t> bytes = checked_product(factors, static_cast<uint64_t>(INT64_MAX));
  return bytes ? static_cast<int64_t>(*bytes / factors.back()) : -1;
}

int64_t stored_value_count(hid_t dataset, uint64_t bytes_per_value, const std::string& context,
                           const std::string& item) {
  const std::vector<hsize_t> dims = dataset_shape(dataset);
  std::string shape;
  for (size_t i = 0; i < dims.size(); ++i) shape += (i ? ", " : "") + std::to_string(dims[i]);
  const int64_t declared = checked_value_count(dims, bytes_per_value);
  if (declared < 0)
    throw InputError(context + ": " + item + " declares shape [" + shape +
                     "], too many values to read into memory");
  const int64_t stored = values_stored(dataset, declared);
  if (declared - stored > kMaxUnstoredValues)
    throw InputError(context + ": " + item + " declares " + std::to_string(declared) + " values (shape [" + shape +
                     "]) but the file stores " + std::to_string(stored) + " of them");
  return declared;
}

}  // namespace kpe
