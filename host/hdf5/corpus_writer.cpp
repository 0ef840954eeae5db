#include "host/hdf5/corpus_writer.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "engine/base/corpus_text.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/motion/conform.h"
#include "engine/motion/corpus_checks.h"
#include "engine/motion/skeleton.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/corpus_writer_impl.h"
#include "host/hdf5/growing_dataset.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/resumable_import_record.h"
#include "host/hdf5/sequence_names.h"
#include "host/hdf5/sequence_offsets.h"

namespace kpe {

bool is_corpus_dataset(const std::string& top) {
  return top == "joints" || top == "offsets" || top == "names" || top == "texts" || top == "fps";
}

void check_header(const std::string& path, const CorpusHeader& header) {
  const Skeleton& skeleton = naming_item(
      path, "skeleton", [&]() -> const Skeleton& { return skeleton_by_name(header.skeleton); });
  check_joint_count(path, skeleton, header.num_joints);
  check_fps(path, header.fps);
  naming_item(path, "up_axis", [&] { return up_axis_from_id(header.up_axis); });
  naming_item(path, "units", [&] { return metres_per_unit(header.units); });
}

void check_layout(const std::string& path, const CorpusLayout& layout) {
  if (layout.chunk_frames < 1)
    throw Error(path + ": chunks of " + std::to_string(layout.chunk_frames) +
                " frames (at least 1 needed)");
}

H5Handle create_joints(hid_t file, const CorpusLayout& layout, int num_joints,
                       const std::string& context) {
  const bool fixed = layout.total_frames >= 0;
  const hsize_t frames = fixed ? static_cast<hsize_t>(layout.total_frames) : 0;
  const hsize_t joints = static_cast<hsize_t>(num_joints);
  const hsize_t dims[3] = {frames, joints, 3};
  const hsize_t max_dims[3] = {fixed ? frames : H5S_UNLIMITED, joints, 3};
  const H5Handle space(H5Screate_simple(3, dims, max_dims));
  const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  // HDF5 cannot chunk an empty fixed-size dataset; it needs no chunks.
  if (!fixed || (layout.gzip_level > 0 && frames > 0)) {
    const hsize_t chunk_frames = static_cast<hsize_t>(layout.chunk_frames);
    const hsize_t chunk[3] = {fixed ? std::min(frames, chunk_frames) : chunk_frames, joints, 3};
    H5Pset_chunk(dcpl.get(), 3, chunk);
    if (layout.gzip_level > 0) H5Pset_deflate(dcpl.get(), static_cast<unsigned>(layout.gzip_level));
  }
  return checked_h5(H5Dcreate2(file, "joints", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                               dcpl.get(), H5P_DEFAULT),
                    context, "cannot create dataset '/joints'");
}

void create_groups_of(hid_t file, const std::string& name, const std::string& path) {
  for (size_t slash = name.find('/'); slash != std::string::npos; slash = name.find('/', slash + 1)) {
    const std::string group = name.substr(0, slash);
    if (!has_link(file, group))
      checked_h5(H5Gcreate2(file, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                 "cannot create group '/" + group + "'");
  }
}

void write_root_attributes(hid_t f, const CorpusHeader& header, const std::string& path) {
  write_string_attribute(f, "skeleton", header.skeleton, path);
  write_double_attribute(f, "fps", header.fps, path);
  write_string_attribute(f, "up_axis", header.up_axis, path);
  write_string_attribute(f, "units", header.units, path);
}

std::vector<std::string> added_dataset_names(hid_t file, const std::string& skipped_group) {
  std::vector<std::string> links;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC,
           [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
             static_cast<std::vector<std::string>*>(out)->emplace_back(name);
             return 0;
           },
           &links);
  std::vector<std::string> added;
  for (const std::string& link : links) {
    const std::string top = link.substr(0, link.find('/'));
    if (is_corpus_dataset(top) || top == skipped_group) continue;
    const H5Handle object(H5Oopen(file, link.c_str(), H5P_DEFAULT));
    if (object && H5Iget_type(object.get()) == H5I_DATASET) added.push_back(link);
  }
  return added;
}

namespace {

// The per-sequence datasets; empty texts or fps are not written.
struct SequenceTables {
  std::span<const int64_t> offsets;
  std::span<const std::string> names, texts;
  std::span<const double> fps;
};

void write_added_datasets(hid_t file, const StringDatasets& datasets, const std::string& path) {
  for (const auto& [name, values] : datasets) {
    create_groups_of(file, name, path);
    write_string_dataset(file, name, values, path);
  }
}

// Everything after /joints: the per-sequence datasets and the root
// attributes; then closes the file.
void finish_corpus_file(H5Handle& file, const std::string& path, const CorpusHeader& header,
                        const SequenceTables& tables, const StringDatasets& added = {}) {
  const hid_t f = file.get();
  write_added_datasets(f, added, path);
  write_vector_dataset(f, "offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, tables.offsets.data(),
                       tables.offsets.size(), path);
  write_string_dataset(f, "names", tables.names, path);
  if (!tables.texts.empty()) write_string_dataset(f, "texts", tables.texts, path);
  if (!tables.fps.empty())
    write_vector_dataset(f, "fps", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, tables.fps.data(),
                         tables.fps.size(), path);
  write_root_attributes(f, header, path);
  check_h5(H5Fclose(file.release()), path, "cannot finish writing the file");
}

}  // namespace

void CorpusWriter::Impl::check_sequence(const std::string& name, std::span<const float> values,
                                        double rate) const {
  if (const std::string problem = corpus_text_problem(name); !problem.empty())
    throw InputError(path + ": sequence " + shown_text(name) + ": the name " + problem);
  if (values.size() % frame_floats() != 0)
    throw InputError(path + ": sequence " + shown_text(name) + ": " + std::to_string(values.size()) +
                     " coordinates are not a whole number of frames of " +
                     std::to_string(header.num_joints) + " x 3");
  const auto frames = static_cast<int64_t>(values.size() / frame_floats());
  const int64_t range[2] = {0, frames};
  check_sequence_offsets(path, range, std::span(&name, 1), frames, "/joints", 2);
  checked_kp_length(path, name, frames, rate);
  check_coordinate_frames(path, name, 0, header.num_joints, metres_per_unit(header.units), values);
  if (layout.total_frames >= 0 && offsets.back() + frames > layout.total_frames)
    throw Error(path + ": sequence " + shown_text(name) + " goes past the " +
                std::to_string(layout.total_frames) + " frames the writer was opened for");
}

void CorpusWriter::Impl::buffer_frames(std::span<const float> values) {
  const size_t capacity = static_cast<size_t>(layout.chunk_frames) * frame_floats();
  for (size_t done = 0; done < values.size();) {
    const size_t take = std::min(values.size() - done, capacity - buffer.size());
    buffer.insert(buffer.end(), values.begin() + done, values.begin() + done + take);
    done += take;
    if (buffer.size() == capacity) flush();
  }
}

// Whole chunks at chunk boundaries, so each chunk is written (and deflated)
// once; only the last one may be partial.
void CorpusWriter::Impl::flush() {
  const int64_t count = buffered();
  if (count == 0) return;
  Hdf5Lock lock;
  const hsize_t joints_per_frame = static_cast<hsize_t>(header.num_joints);
  if (layout.total_frames < 0) {
    const hsize_t dims[3] = {static_cast<hsize_t>(written + count), joints_per_frame, 3};
    check_h5(H5Dset_extent(joints.get(), dims), path, "cannot extend dataset '/joints'");
  }
  const H5Handle file_space(H5Dget_space(joints.get()));
  const hsize_t start[3] = {static_cast<hsize_t>(written), 0, 0};
  const hsize_t size[3] = {static_cast<hsize_t>(count), joints_per_frame, 3};
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr);
  const H5Handle mem_space(H5Screate_simple(3, size, nullptr));
  check_h5(H5Dwrite(joints.get(), H5T_NATIVE_FLOAT, mem_space.get(), file_space.get(), H5P_DEFAULT,
                    buffer.data()),
           path, "cannot write dataset '/joints' frames " + std::to_string(written) + ".." +
                     std::to_string(written + count - 1));
  written += count;
  buffer.clear();
}

void CorpusWriter::Impl::grow(const std::string& name, hid_t file_type, hid_t mem_type, const void* data,
                              hsize_t count) {
  if (!on_disk.contains(name)) grown.push_back(name);
  hsize_t& stored = on_disk[name];
  grow_vector_dataset(file.get(), name, file_type, mem_type, data, stored, count, path);
  stored = count;
}

void CorpusWriter::Impl::grow(const std::string& name, std::span<const std::string> values) {
  if (!on_disk.contains(name)) grown.push_back(name);
  hsize_t& stored = on_disk[name];
  if (values.size() < stored)
    throw Error(path + ": dataset '/" + name + "' of a resumable corpus shrank from " + std::to_string(stored) +
                " to " + std::to_string(values.size()) + " values");
  create_groups_of(file.get(), name, path);
  grow_string_dataset(file.get(), name, values, stored, path);
  stored = values.size();
}

// A resumable file's tables as they stand, each written from where the
// file's copy ends.
void CorpusWriter::Impl::write_tables() {
  grow("offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, offsets.data(), offsets.size());
  grow("names", names);
  if (any_text) grow("texts", texts);
  if (any_fps) grow("fps", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, fps.data(), fps.size());
  for (const auto& [name, values] : added) grow(name, values);
}

CorpusWriter::CorpusWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

CorpusWriter::CorpusWriter(const std::string& path, const CorpusHeader& header, bool force,
                           const CorpusLayout& layout) {
  check_header(path, header);
  check_layout(path, layout);
  impl_ = std::make_unique<Impl>(path, header, force, layout, false);
  Hdf5Lock lock;
  impl_->file = create_hdf5_file(impl_->output.temp_path(), path);
  impl_->joints = create_joints(impl_->file.get(), layout, header.num_joints, path);
}

CorpusWriter::~CorpusWriter() = default;
CorpusWriter::CorpusWriter(CorpusWriter&&) noexcept = default;
CorpusWriter& CorpusWriter::operator=(CorpusWriter&&) noexcept = default;

void CorpusWriter::append(const std::string& name, std::span<const float> joints,
                          std::optional<double> fps, std::optional<std::string> text) {
  Impl& w = *impl_;
  if (w.committed) throw Error(w.path + ": append after commit");
  if (fps) check_sequence_fps(w.path, name, *fps);
  const double rate = fps.value_or(w.header.fps);
  w.check_sequence(name, joints, rate);
  if (const std::string problem = text ? corpus_text_problem(*text) : ""; !problem.empty())
    throw InputError(w.path + ": sequence " + shown_text(name) + ": the text " + problem);
  w.names.push_back(name);
  w.offsets.push_back(w.offsets.back() + static_cast<int64_t>(joints.size() / w.frame_floats()));
  w.fps.push_back(rate);
  w.any_fps |= fps.has_value();
  w.texts.push_back(text.value_or(""));
  w.any_text |= text.has_value();
  w.buffer_frames(joints);
}

void CorpusWriter::add_string_dataset(const std::string& name, std::vector<std::string> values) {
  Impl& w = *impl_;
  if (std::any_of(w.added.begin(), w.added.end(), [&](const auto& a) { return a.first == name; }))
    throw Error(w.path + ": cannot add dataset '/" + name + "' (added twice)");
  set_string_dataset(name, std::move(values));
}

void CorpusWriter::set_string_dataset(const std::string& name, std::vector<std::string> values) {
  Impl& w = *impl_;
  if (w.committed) throw Error(w.path + ": dataset added after commit");
  const std::string top = name.substr(0, name.find('/'));
  if (name.empty() || name.front() == '/' || name.back() == '/' || is_corpus_dataset(top) || top == kResumeGroupName)
    throw Error(w.path + ": cannot add dataset '/" + name + "' (empty or taken by the corpus)");
  const auto it = std::find_if(w.added.begin(), w.added.end(), [&](const auto& a) { return a.first == name; });
  if (it == w.added.end())
    w.added.emplace_back(name, std::move(values));
  else
    it->second = std::move(values);
}

std::vector<std::string> CorpusWriter::string_dataset(const std::string& name) const {
  const auto it = std::find_if(impl_->added.begin(), impl_->added.end(), [&](const auto& a) { return a.first == name; });
  return it == impl_->added.end() ? std::vector<std::string>{} : it->second;
}


void CorpusWriter::commit() {
  Impl& w = *impl_;
  if (w.committed) throw Error(w.path + ": commit called twice");
  w.flush();
  if (w.layout.total_frames >= 0 && w.written != w.layout.total_frames)
    throw Error(w.path + ": " + std::to_string(w.written) + " frames appended but the writer was "
                "opened for " + std::to_string(w.layout.total_frames));
  {
    Hdf5Lock lock;
    w.joints.reset();
    if (w.resumable) {
      w.finish_resumable();
    } else {
      finish_corpus_file(w.file, w.path, w.header,
                         {w.offsets, w.names, w.any_text ? w.texts : std::span<const std::string>(),
                          w.any_fps ? w.fps : std::span<const double>()},
                         w.added);
    }
  }
  w.output.commit();
  w.committed = true;
}

const CorpusHeader& CorpusWriter::header() const { return impl_->header; }
std::span<const std::string> CorpusWriter::names() const { return impl_->names; }
std::span<const std::string> CorpusWriter::texts() const { return impl_->texts; }
int64_t CorpusWriter::sequences() const { return static_cast<int64_t>(impl_->names.size()); }
int64_t CorpusWriter::frames() const { return impl_->offsets.back(); }
int64_t CorpusWriter::buffered_frames() const { return impl_->buffered(); }
int64_t CorpusWriter::chunk_frames() const { return impl_->layout.chunk_frames; }

// --- The whole-corpus writer of corpus_file.h ---

// Not a loop over CorpusWriter: it checks the structure of the data as
// CorpusReader::open does but not each coordinate, so that tests can build
// the bad corpora the reader must refuse, and it writes /joints in one call
// without copying it through a chunk buffer.
void write_corpus(const std::string& path, const CorpusData& data, bool force, int gzip_level,
                  int64_t chunk_frames) {
  const CorpusHeader header{data.skeleton, data.num_joints, data.fps, data.up_axis, data.units};
  check_header(path, header);
  check_layout(path, {chunk_frames, gzip_level, -1});
  const size_t frame_floats = static_cast<size_t>(data.num_joints) * 3;
  if (data.joints.size() % frame_floats != 0)
    throw InputError(path + ": joint array is not a whole number of frames of " +
                     std::to_string(data.num_joints) + " x 3 floats");
  const auto frames = static_cast<int64_t>(data.joints.size() / frame_floats);
  check_sequence_offsets(path, data.offsets, data.names, frames, "/joints", 2);
  check_sequence_names(path, data.names);
  if (!data.texts.empty()) check_entry_count(path, "/texts", data.texts.size(), data.names.size());
  if (!data.sequence_fps.empty()) {
    check_entry_count(path, "/fps", data.sequence_fps.size(), data.names.size());
    for (size_t n = 0; n < data.names.size(); ++n)
      check_sequence_fps(path, data.names[n], data.sequence_fps[n]);
  }

  AtomicOutput output(path, force);
  {
    Hdf5Lock lock;
    H5Handle file = create_hdf5_file(output.temp_path(), path);
    {
      const H5Handle joints = create_joints(
          file.get(), {chunk_frames, gzip_level, frames}, data.num_joints, path);
      if (frames > 0)
        check_h5(H5Dwrite(joints.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                          data.joints.data()),
                 path, "cannot write dataset '/joints'");
    }
    finish_corpus_file(file, path, header, {data.offsets, data.names, data.texts, data.sequence_fps});
  }
  output.commit();
}

}  // namespace kpe
