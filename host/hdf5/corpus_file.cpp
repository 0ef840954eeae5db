#include "host/hdf5/corpus_file.h"

#include <algorithm>
#include <sstream>

#include "engine/base/error.h"
#include "engine/motion/conform_batch.h"
#include "engine/motion/corpus_checks.h"
#include "host/hdf5/deflate_chunk_reader.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/sequence_offsets.h"
#include "host/hdf5/stored_values.h"

namespace kpe {
namespace {

std::string shape_text(const std::vector<hsize_t>& shape) {
  std::ostringstream out;
  out << '[';
  for (size_t i = 0; i < shape.size(); ++i) out << (i ? ", " : "") << shape[i];
  out << ']';
  return out.str();
}

H5Handle open_joints(hid_t file, const std::string& context, const Skeleton& skeleton,
                     int& num_joints, int64_t& frames) {
  if (!has_link(file, "joints")) throw InputError(context + ": missing dataset '/joints'");
  H5Handle joints = checked_h5(H5Dopen2(file, "joints", H5P_DEFAULT), context,
                               "cannot open dataset '/joints'", ErrorCategory::input);
  const H5Handle type(H5Dget_type(joints.get()));
  const size_t bytes = H5Tget_size(type.get());
  if (H5Tget_class(type.get()) != H5T_FLOAT || (bytes != 4 && bytes != 8))
    throw InputError(context + ": dataset '/joints' must be float32 or float64, not " +
                     type_description(type.get()));
  const std::vector<hsize_t> shape = dataset_shape(joints.get());
  if (shape.size() != 3 || shape[2] != 3)
    throw InputError(context + ": dataset '/joints' must have shape [frames, joints, 3], not " +
                     shape_text(shape));
  check_joint_count(context, skeleton, static_cast<int64_t>(shape[1]));
  num_joints = static_cast<int>(shape[1]);
  frames = static_cast<int64_t>(shape[0]);
  return joints;
}

SourceFormat read_format(hid_t file, const std::string& context, Hdf5Inventory& inventory) {
  SourceFormat format;
  format.fps = read_number_attribute(file, "fps", context);
  check_fps(context, format.fps);
  if (const auto up = read_optional_string_attribute(file, "up_axis", context, &inventory))
    format.up = naming_item(context, "attribute 'up_axis'", [&] { return up_axis_from_id(*up); });
  if (const auto units = read_optional_string_attribute(file, "units", context, &inventory))
    format.metres_per_unit =
        naming_item(context, "attribute 'units'", [&] { return metres_per_unit(*units); });
  return format;
}

// Hash slots of the chunk cache: a prime well above the chunks it holds.
constexpr size_t kChunkCacheSlots = 10007;

}  // namespace

struct CorpusReader::Impl {
  std::string path;
  H5Handle file, joints;
  const Skeleton* skeleton = nullptr;
  SourceFormat format;
  int num_joints = 0;
  int64_t frames = 0;
  std::vector<int64_t> offsets;
  std::vector<int64_t> kp_lengths;  // frames of each sequence at 30 fps
  std::vector<std::string> names, texts;
  std::vector<double> fps;  // [N] from /fps, or empty
  double max_fps = 0;
  int64_t chunk_cache_bytes = 0;
  // A gzip-chunked /joints, inflated on the pool; null for other layouts.
  std::unique_ptr<DeflateChunkReader> deflate;

  double fps_of(size_t n) const { return fps.empty() ? format.fps : fps[n]; }
  SourceFormat format_of(int64_t n) const {
    SourceFormat f = format;
    f.fps = fps_of(static_cast<size_t>(n));
    return f;
  }
  void read_sequence_fps();
  void set_chunk_cache();

  void check_range(int64_t first, int64_t count) const;
  // Resampling can shorten a sequence below the 2 frames KP needs: refused
  // on open, before any output exists.
  void set_kp_lengths();
  // Source frames of the last read, kept to reuse their storage.
  mutable std::vector<float> source;
  // read_source reads whole sequences: /joints is checked against what the
  // file stores before the first (a crafted /offsets must not size it).
  mutable bool stored_checked = false;

  // Into `source`, on `pool` where given and the layout allows.
  void read_frames(int64_t first_frame, int64_t count, ThreadPool* pool = nullptr) const;
  // The source of sequences as conform_entries reads them, joints from
  // `first_frame` on in `source`.
  SourceBatch source_batch(int64_t first_frame) const;
  // The entries of `range`, in order: its sequences, the first and last
  // maybe pieces with their halo frames.
  std::vector<SourceEntry> entries_of(const SequenceRange& range) const;
};

void CorpusReader::Impl::read_sequence_fps() {
  max_fps = format.fps;
  if (!has_link(file.get(), "fps")) return;
  fps = read_float64_dataset(file.get(), "fps", path);
  check_entry_count(path, "/fps", fps.size(), names.size());
  for (size_t n = 0; n < fps.size(); ++n) check_sequence_fps(path, names[n], fps[n]);
  max_fps = fps.empty() ? format.fps : *std::max_element(fps.begin(), fps.end());
}

void CorpusReader::Impl::set_chunk_cache() {
  chunk_cache_bytes = chunk_row_bytes(joints.get());
  if (chunk_cache_bytes == 0) return;
  const H5Handle dapl(H5Pcreate(H5P_DATASET_ACCESS));
  H5Pset_chunk_cache(dapl.get(), kChunkCacheSlots, static_cast<size_t>(chunk_cache_bytes), 1.0);
  // Closed first: a second open of a dataset still open shares its cache.
  joints.reset();
  joints = checked_h5(H5Dopen2(file.get(), "joints", dapl.get()), path, "cannot open dataset '/joints'",
                      ErrorCategory::input);
  deflate = DeflateChunkReader::open(joints.get(), path);
  // It holds two rows of chunks between reads: the kept one and the next.
  if (deflate) chunk_cache_bytes = 2 * deflate->row_bytes();
}

void CorpusReader::Impl::set_kp_lengths() {
  kp_lengths.resize(names.size());
  for (size_t n = 0; n < names.size(); ++n)
    kp_lengths[n] = checked_kp_length(path, names[n], offsets[n + 1] - offsets[n], fps_of(n));
}

void CorpusReader::Impl::check_range(int64_t first, int64_t count) const {
  if (first < 0 || count < 0 || first + count > static_cast<int64_t>(names.size()))
    throw Error(path + ": sequences " + std::to_string(first) + ".." +
                std::to_string(first + count - 1) + " are outside the corpus (" +
                std::to_string(names.size()) + " sequences)");
}

// One hyperslab read; HDF5 converts float64 files to float32 on the way.
void CorpusReader::Impl::read_frames(int64_t first_frame, int64_t count, ThreadPool* pool) const {
  source.resize(static_cast<size_t>(count) * num_joints * 3);
  if (count == 0) return;
  if (deflate && pool) return deflate->read(first_frame, count, source.data(), *pool);
  Hdf5Lock lock;
  const H5Handle file_space(H5Dget_space(joints.get()));
  const hsize_t start[3] = {static_cast<hsize_t>(first_frame), 0, 0};
  const hsize_t size[3] = {static_cast<hsize_t>(count), static_cast<hsize_t>(num_joints), 3};
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr);
  const H5Handle mem_space(H5Screate_simple(3, size, nullptr));
  check_h5(H5Dread(joints.get(), H5T_NATIVE_FLOAT, mem_space.get(), file_space.get(), H5P_DEFAULT,
                   source.data()),
           path,
           "cannot read dataset '/joints' frames " + std::to_string(first_frame) + ".." +
               std::to_string(first_frame + count - 1),
           ErrorCategory::input);
}

SourceBatch CorpusReader::Impl::source_batch(int64_t first_frame) const {
  return {.joints = source.data(), .first_frame = first_frame, .num_joints = num_joints, .offsets = offsets,
          .format = format, .fps = fps};
}

std::vector<SourceEntry> CorpusReader::Impl::entries_of(const SequenceRange& range) const {
  std::vector<SourceEntry> entries;
  for (int64_t n = range.first; n < range.first + range.count; ++n) entries.push_back({n, 0, kp_lengths[n]});
  if (!entries.empty()) {
    entries.front().k0 = range.begin - range.halo_before();
    entries.back().k1 = range.end + range.halo_after();
  }
  return entries;
}

CorpusReader::CorpusReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CorpusReader::~CorpusReader() = default;
CorpusReader::CorpusReader(CorpusReader&&) noexcept = default;
CorpusReader& CorpusReader::operator=(CorpusReader&&) noexcept = default;

CorpusReader CorpusReader::open(const std::string& path) {
  auto c = std::make_unique<Impl>();
  c->path = path;
  Hdf5Lock lock;
  Hdf5Input input = open_hdf5_file(path);
  c->file = std::move(input.file);
  const hid_t file = c->file.get();
  const std::string skeleton = read_string_attribute(file, "skeleton", path, &input.inventory);
  c->skeleton = &naming_item(path, "attribute 'skeleton'",
                             [&]() -> const Skeleton& { return skeleton_by_name(skeleton); });
  c->format = read_format(file, path, input.inventory);
  c->joints = open_joints(file, path, *c->skeleton, c->num_joints, c->frames);
  c->names = read_string_dataset(file, "names", path, &input.inventory);
  if (has_link(file, "texts")) c->texts = read_string_dataset(file, "texts", path, &input.inventory);
  if (!c->texts.empty()) check_entry_count(path, "/texts", c->texts.size(), c->names.size());
  c->offsets = read_int64_dataset(file, "offsets", path);
  check_sequence_offsets(path, c->offsets, c->names, c->frames, "/joints", 2);
  c->set_chunk_cache();
  c->read_sequence_fps();
  c->set_kp_lengths();
  return CorpusReader(std::move(c));
}

const std::string& CorpusReader::path() const { return impl_->path; }
const Skeleton& CorpusReader::skeleton() const { return *impl_->skeleton; }
const SourceFormat& CorpusReader::format() const { return impl_->format; }
const std::vector<double>& CorpusReader::sequence_fps() const { return impl_->fps; }
double CorpusReader::max_fps() const { return impl_->max_fps; }
double CorpusReader::read_bytes_per_kp_frame() const {
  return max_fps() / kKpFps * num_joints() * 3 * sizeof(float) + kNumJoints * 3 * sizeof(float);
}
int64_t CorpusReader::chunk_cache_bytes() const { return impl_->chunk_cache_bytes; }

SourceFormat CorpusReader::sequence_format(int64_t n) const { return impl_->format_of(n); }
int CorpusReader::num_joints() const { return impl_->num_joints; }
int64_t CorpusReader::sequences() const { return static_cast<int64_t>(impl_->names.size()); }
int64_t CorpusReader::source_frames() const { return impl_->frames; }
const std::vector<std::string>& CorpusReader::names() const { return impl_->names; }
const std::vector<std::string>& CorpusReader::texts() const { return impl_->texts; }
const std::vector<int64_t>& CorpusReader::source_offsets() const { return impl_->offsets; }

int64_t CorpusReader::kp_frames(int64_t first, int64_t count) const {
  impl_->check_range(first, count);
  int64_t total = 0;
  for (int64_t n = first; n < first + count; ++n) total += impl_->kp_lengths[n];
  return total;
}

const std::vector<int64_t>& CorpusReader::kp_lengths() const { return impl_->kp_lengths; }

MotionBatch CorpusReader::read(int64_t first, int64_t count, ThreadPool& pool) const {
  MotionBatch batch;
  read_into(first, count, batch, pool);
  return batch;
}

void CorpusReader::read_into(int64_t first, int64_t count, MotionBatch& batch, ThreadPool& pool) const {
  impl_->check_range(first, count);
  SequenceRange range{first, count, kp_frames(first, count)};
  if (count > 0) range.end = impl_->kp_lengths[first + count - 1];
  read_into(range, batch, pool);
}

void CorpusReader::read_into(const SequenceRange& range, MotionBatch& batch, ThreadPool& pool) const {
  const Impl& c = *impl_;
  c.check_range(range.first, range.count);
  const std::vector<SourceEntry> entries = c.entries_of(range);
  batch.offsets.assign(1, 0);
  for (const SourceEntry& e : entries) batch.offsets.push_back(batch.offsets.back() + e.k1 - e.k0);
  // Resizing without clearing first: only growth beyond the last batch is
  // zero-filled before being overwritten.
  batch.joints.resize(static_cast<size_t>(batch.frames()) * kNumJoints * 3);
  batch.names.assign(c.names.begin() + range.first, c.names.begin() + range.first + range.count);
  batch.texts.clear();
  if (!c.texts.empty())
    batch.texts.assign(c.texts.begin() + range.first, c.texts.begin() + range.first + range.count);
  if (entries.empty()) {
    c.read_frames(0, 0);
    return;
  }
  const SourceBatch whole = c.source_batch(0);
  const int64_t first_frame = c.offsets[entries.front().sequence] + entry_source_frames(whole, entries.front()).first;
  const int64_t end_frame = c.offsets[entries.back().sequence] + entry_source_frames(whole, entries.back()).end;
  c.read_frames(first_frame, end_frame - first_frame, &pool);
  conform_entries(*c.skeleton, c.source_batch(first_frame), entries, batch.offsets, batch.joints.data(), pool,
                  [&](int64_t n, int64_t frame, std::span<const float> values) {
                    check_coordinate_frames(c.path, c.names[n], frame, c.num_joints, c.format.metres_per_unit,
                                            values);
                  });
}

std::vector<float> CorpusReader::read_source(int64_t n) const {
  const Impl& c = *impl_;
  c.check_range(n, 1);
  if (!c.stored_checked) {
    Hdf5Lock lock;
    stored_value_count(c.joints.get(), sizeof(float), c.path, "dataset '/joints'");
    c.stored_checked = true;
  }
  c.read_frames(c.offsets[n], c.offsets[n + 1] - c.offsets[n]);
  check_coordinate_frames(c.path, c.names[n], 0, c.num_joints, c.format.metres_per_unit, c.source);
  return c.source;
}

CorpusData read_corpus(const std::string& path) {
  const CorpusReader reader = CorpusReader::open(path);
  const auto& c = *reader.impl_;
  {
    // Whole, unlike the batch reads: only what the file stores.
    Hdf5Lock lock;
    stored_value_count(c.joints.get(), sizeof(float), path, "dataset '/joints'");
  }
  c.read_frames(0, c.frames);
  CorpusData data;
  data.skeleton = c.skeleton->name;
  data.fps = c.format.fps;
  data.up_axis = c.format.up == UpAxis::y ? "y" : "z";
  data.units = units_id(c.format.metres_per_unit);
  data.num_joints = c.num_joints;
  data.joints = std::move(c.source);
  data.offsets = c.offsets;
  data.names = c.names;
  data.texts = c.texts;
  data.sequence_fps = c.fps;
  return data;
}

CorpusData corpus_data_of(const MotionBatch& batch) {
  CorpusData data;
  data.skeleton = "kp17";
  data.fps = kKpFps;
  data.num_joints = kNumJoints;
  data.joints = batch.joints;
  data.offsets = batch.offsets;
  data.names = batch.names;
  data.texts = batch.texts;
  return data;
}

}  // namespace kpe
