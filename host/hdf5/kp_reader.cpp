// KpReader (kp_file.h): a KP file opened through its probe, checked
// whole on open, its rows read through chunk caches of one row of chunks.
#include <algorithm>
#include <utility>

#include "engine/base/error.h"
#include "engine/motion/motion.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/kp_checks.h"
#include "host/hdf5/kp_file.h"
#include "host/hdf5/sequence_offsets.h"

namespace kpe {
namespace {


// Checks that `dataset` holds [frames, width] values of `cls` and `bytes`.
std::vector<hsize_t> check_row_dataset(hid_t dataset, const char* name, H5T_class_t cls,
                                       size_t bytes, const char* expected,
                                       const std::string& context) {
  const H5Handle type(H5Dget_type(dataset));
  const bool signed_ok = cls != H5T_INTEGER || H5Tget_sign(type.get()) == H5T_SGN_2;
  if (H5Tget_class(type.get()) != cls || H5Tget_size(type.get()) != bytes || !signed_ok)
    throw InputError(context + ": dataset '/" + name + "' must be " + expected + ", not " +
                     type_description(type.get()));
  const std::vector<hsize_t> shape = dataset_shape(dataset);
  if (shape.size() != 2)
    throw InputError(context + ": dataset '/" + name + "' must have shape [frames, phrases]");
  return shape;
}

KpCompression compression_of(hid_t dataset) {
  const std::vector<std::string> filters = dataset_filters(dataset);
  const auto has = [&](const char* f) {
    return std::find(filters.begin(), filters.end(), f) != filters.end();
  };
  if (has("scaleoffset")) return has("deflate") ? KpCompression::scaleoffset_gzip
                                                : KpCompression::scaleoffset;
  return has("deflate") ? KpCompression::gzip : KpCompression::none;
}

KpFileHeader read_header(hid_t file, const std::string& context, Hdf5Inventory& inventory) {
  KpFileHeader h;
  h.phrases = read_string_dataset(file, "phrases", context, &inventory);
  const std::vector<int64_t> available = read_int64_dataset(file, "available", context);
  h.available.assign(available.begin(), available.end());
  h.threshold = read_number_attribute(file, "threshold", context);
  h.profile = read_string_attribute(file, "profile", context, &inventory);
  h.device = read_string_attribute(file, "device", context, &inventory);
  h.engine_version = read_string_attribute(file, "engine_version", context, &inventory);
  h.skeleton = read_string_attribute(file, "skeleton", context, &inventory);
  h.source = read_string_attribute(file, "source", context, &inventory);
  return h;
}

void read_rows(hid_t dataset, hid_t mem_type, int64_t first, int64_t count, int64_t width,
               void* out, const std::string& context, const char* name) {
  if (count == 0) return;
  const H5Handle file_space(H5Dget_space(dataset));
  const hsize_t start[2] = {static_cast<hsize_t>(first), 0};
  const hsize_t size[2] = {static_cast<hsize_t>(count), static_cast<hsize_t>(width)};
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr);
  const H5Handle mem_space(H5Screate_simple(2, size, nullptr));
  check_h5(H5Dread(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, out), context,
           std::string("cannot read dataset '/") + name + "' rows " + std::to_string(first) +
               ".." + std::to_string(first + count - 1),
           ErrorCategory::input);
}

}  // namespace


struct KpReader::Impl {
  std::string path;
  H5Handle file, kp, indicators;
  KpFileHeader header;
  double fps = kKpFps;
  int64_t frames = 0;
  std::vector<int64_t> offsets;
  std::vector<std::string> names;
  int64_t kp_cache_bytes = 0, indicators_cache_bytes = 0;

  void check_range(int64_t first, int64_t count) const {
    if (first < 0 || count < 0 || first + count > frames)
      throw Error(path + ": rows " + std::to_string(first) + ".." +
                  std::to_string(first + count - 1) + " are outside '/kp' (" +
                  std::to_string(frames) + " rows)");
  }
};

KpReader::KpReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KpReader::~KpReader() = default;
KpReader::KpReader(KpReader&&) noexcept = default;
KpReader& KpReader::operator=(KpReader&&) noexcept = default;

KpReader KpReader::open(const std::string& path) {
  auto r = std::make_unique<Impl>();
  r->path = path;
  Hdf5Lock lock;
  Hdf5Input input = open_hdf5_file(path);
  r->file = std::move(input.file);
  if (!has_link(r->file.get(), "kp")) throw InputError(path + ": missing dataset '/kp' (not a KP file)");
  r->header = read_header(r->file.get(), path, input.inventory);
  r->fps = read_number_attribute(r->file.get(), "fps", path);
  check_kp_fps(path, r->fps);
  r->kp = open_row_dataset(r->file.get(), "kp", path, r->kp_cache_bytes);
  const auto shape = check_row_dataset(r->kp.get(), "kp", H5T_INTEGER, 1, "int8", path);
  r->frames = static_cast<int64_t>(shape[0]);
  const size_t width = shape[1];
  if (r->header.phrases.size() != width || r->header.available.size() != width)
    throw InputError(path + ": dataset '/kp' has " + std::to_string(width) + " columns but '/phrases' " +
                     std::to_string(r->header.phrases.size()) + " and '/available' " +
                     std::to_string(r->header.available.size()) + " entries");
  if (has_link(r->file.get(), "indicators")) {
    r->indicators = open_row_dataset(r->file.get(), "indicators", path, r->indicators_cache_bytes);
    if (check_row_dataset(r->indicators.get(), "indicators", H5T_FLOAT, 4, "float32", path) != shape)
      throw InputError(path + ": dataset '/indicators' does not have the shape of '/kp'");
  }
  r->header.with_indicators = r->indicators.valid();
  r->header.compression = compression_of(r->kp.get());
  r->header.total_frames = r->frames;
  r->names = read_string_dataset(r->file.get(), "names", path, &input.inventory);
  r->offsets = read_int64_dataset(r->file.get(), "offsets", path);
  check_sequence_offsets(path, r->offsets, r->names, r->frames, "/kp", 0);
  return KpReader(std::move(r));
}

const std::string& KpReader::path() const { return impl_->path; }
const KpFileHeader& KpReader::header() const { return impl_->header; }
double KpReader::fps() const { return impl_->fps; }
int64_t KpReader::frames() const { return impl_->frames; }
int64_t KpReader::sequences() const { return static_cast<int64_t>(impl_->names.size()); }
int KpReader::width() const { return static_cast<int>(impl_->header.phrases.size()); }
const std::vector<int64_t>& KpReader::offsets() const { return impl_->offsets; }
const std::vector<std::string>& KpReader::names() const { return impl_->names; }
int64_t KpReader::chunk_cache_bytes() const { return impl_->kp_cache_bytes + impl_->indicators_cache_bytes; }

std::vector<int8_t> KpReader::read_kp(int64_t first, int64_t count) const {
  impl_->check_range(first, count);
  std::vector<int8_t> out(static_cast<size_t>(count) * width());
  Hdf5Lock lock;
  read_rows(impl_->kp.get(), H5T_NATIVE_INT8, first, count, width(), out.data(), impl_->path, "kp");
  check_kp_classes(impl_->path, out, first, width());
  return out;
}

std::vector<float> KpReader::read_indicators(int64_t first, int64_t count) const {
  if (!impl_->indicators) throw Error(impl_->path + ": no dataset '/indicators' in this file");
  impl_->check_range(first, count);
  std::vector<float> out(static_cast<size_t>(count) * width());
  Hdf5Lock lock;
  read_rows(impl_->indicators.get(), H5T_NATIVE_FLOAT, first, count, width(), out.data(),
            impl_->path, "indicators");
  return out;
}

}  // namespace kpe
