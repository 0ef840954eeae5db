// The resumable writer's checkpoints, its reopening after an interruption,
// and the record (see resumable_import_record.h).
#include "host/hdf5/resumable_import_record.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string_view>
#include <utility>

#include "engine/base/error.h"
#include "engine/motion/corpus_checks.h"
#include "host/hdf5/contained_call.h"
#include "host/hdf5/corpus_writer_impl.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/resume_record_slots.h"
#include "host/hdf5/sequence_offsets.h"

namespace kpe {
namespace {

constexpr const char* kResumeFingerprint = "resume/fingerprint";
// The record's count of /joints frames.
constexpr const char* kJointsCount = "joints";
// Every chunk a run wrote past its record takes an entry in the chunk
// index, more than this many bytes of the file.
constexpr int64_t kMinChunkEntryBytes = 16;

[[noreturn]] void no_whole_record(const std::string& partial) {
  throw InputError(partial + ": no whole resume record (not the partial file of a kpe import, or damaged)");
}

// A descriptor closed on scope exit unless released.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(Descriptor&& other) noexcept : fd_(other.release()) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

// The partial file, refused unless it is a regular file (a FIFO would block).
Descriptor open_partial(const std::string& partial, int flags) {
  Descriptor fd(::open(partial.c_str(), flags | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) throw InputError(partial + ": cannot open the partial file (" + std::strerror(errno) + ")");
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0 || !S_ISREG(info.st_mode)) throw InputError(partial + ": not a regular file");
  ::fcntl(fd.get(), F_SETFL, ::fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
  return fd;
}

int64_t file_bytes(int fd) {
  struct stat info {};
  return ::fstat(fd, &info) == 0 ? static_cast<int64_t>(info.st_size) : 0;
}

const RecordedDataset* recorded(const RecordSlot& slot, const std::string& name) {
  const auto it = std::find_if(slot.datasets.begin(), slot.datasets.end(), [&](const auto& d) { return d.name == name; });
  return it == slot.datasets.end() ? nullptr : &*it;
}

// The address of the object at `name`.
uint64_t address_of(hid_t file, const std::string& name, const std::string& context) {
  const H5Handle object = checked_h5(H5Oopen(file, name.c_str(), H5P_DEFAULT), context, "cannot open '/" + name + "'");
  H5O_info_t info;
  check_h5(H5Oget_info2(object.get(), &info, H5O_INFO_BASIC), context, "cannot locate '/" + name + "'");
  return info.addr;
}

// read(dataset, ".") on a dataset the record names, opened by its address;
// errors name it.
template <class Read>
auto read_recorded(hid_t from, uint64_t address, const std::string& name, const std::string& partial, Read read) {
  const H5Handle dataset = checked_h5(H5Oopen_by_addr(from, address), partial, "cannot open dataset '/" + name + "'",
                                      ErrorCategory::input);
  if (H5Iget_type(dataset.get()) != H5I_DATASET)
    throw InputError(partial + ": the resume record's '/" + name + "' is not a dataset");
  try {
    return read(dataset.get(), std::string("."));
  } catch (const InputError& e) {
    std::string message = e.what();
    const std::string self = "'/.'";
    if (const size_t at = message.find(self); at != std::string::npos) message.replace(at, self.size(), "'/" + name + "'");
    throw InputError(message);
  }
}

// A damaged /joints may declare any extent (HDF5 cuts one chunk by chunk
// over the whole extent it drops: 1.4e17 frames would spin for ever), so
// the extent is checked against the record and the file's size before
// anything is read or resized.
void check_joints_extent(const std::string& partial, hid_t joints, uint64_t frames, int64_t bytes) {
  const std::vector<hsize_t> shape = dataset_shape(joints);
  if (shape.size() != 3) throw InputError(partial + ": dataset '/joints' is not [frames, joints, 3]");
  const H5Handle dcpl(H5Dget_create_plist(joints));
  hsize_t chunk[3];
  if (H5Pget_chunk(dcpl.get(), 3, chunk) != 3 || chunk[0] == 0)
    throw InputError(partial + ": dataset '/joints' is not chunked");
  if (shape[0] < frames)
    throw InputError(partial + ": dataset '/joints' holds " + std::to_string(shape[0]) + " frames, fewer than the " +
                     std::to_string(frames) + " its resume record counts");
  const uint64_t chunks_past = (shape[0] - frames) / chunk[0] + 1;
  if (chunks_past > static_cast<uint64_t>(bytes / kMinChunkEntryBytes))
    throw InputError(partial + ": dataset '/joints' declares " + std::to_string(shape[0]) + " frames, more than a " +
                     std::to_string(bytes) + "-byte file holds past the " + std::to_string(frames) +
                     " of its resume record (damaged)");
}

// The header and the chunk of `joints` of a partial file, checked as a
// reader and the writer that continues it need them.
std::pair<CorpusHeader, CorpusLayout> partial_header(hid_t f, hid_t joints, const std::string& partial) {
  CorpusHeader header;
  header.skeleton = read_string_attribute(f, "skeleton", partial, nullptr);
  header.fps = read_number_attribute(f, "fps", partial);
  header.up_axis = read_string_attribute(f, "up_axis", partial, nullptr);
  header.units = read_string_attribute(f, "units", partial, nullptr);
  const std::vector<hsize_t> shape = dataset_shape(joints);
  if (shape.size() != 3) throw InputError(partial + ": dataset '/joints' is not [frames, joints, 3]");
  header.num_joints = static_cast<int>(std::min<hsize_t>(shape[1], 1 << 20));
  check_header(partial, header);
  const H5Handle dcpl(H5Dget_create_plist(joints));
  hsize_t chunk[3];
  if (H5Pget_chunk(dcpl.get(), 3, chunk) != 3) throw InputError(partial + ": dataset '/joints' is not chunked");
  const int64_t chunk_bytes = static_cast<int64_t>(std::min<hsize_t>(chunk[0], kMaxResumableChunkBytes)) *
                              header.num_joints * 3 * static_cast<int64_t>(sizeof(float));
  if (chunk_bytes > kMaxResumableChunkBytes)
    throw InputError(partial + ": dataset '/joints' has chunks of " + std::to_string(chunk[0]) + " frames, over the " +
                     std::to_string(kMaxResumableChunkBytes) + " bytes a resumed import buffers");
  CorpusLayout layout;
  layout.chunk_frames = static_cast<int64_t>(chunk[0]);
  return {header, layout};
}

// The first `count` numbers of a rank-1 dataset.
template <class T>
std::vector<T> read_numbers_head(hid_t f, const std::string& name, uint64_t count, hid_t mem_type,
                                 const std::string& partial) {
  const H5Handle dataset = checked_h5(H5Dopen2(f, name.c_str(), H5P_DEFAULT), partial,
                                      "cannot open dataset '/" + name + "'", ErrorCategory::input);
  const std::vector<hsize_t> shape = dataset_shape(dataset.get());
  if (shape.size() != 1 || shape[0] < count)
    throw InputError(partial + ": dataset '/" + name + "' holds fewer than the " + std::to_string(count) +
                     " values its resume record counts");
  std::vector<T> values(count);
  if (count == 0) return values;
  const H5Handle file_space(H5Dget_space(dataset.get()));
  const hsize_t start = 0, size = count;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &size, nullptr);
  const H5Handle mem_space(H5Screate_simple(1, &size, nullptr));
  check_h5(H5Dread(dataset.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, values.data()), partial,
           "cannot read dataset '/" + name + "'", ErrorCategory::input);
  return values;
}

std::vector<std::string> recorded_fingerprint(hid_t from, const RecordSlot& slot, const std::string& partial) {
  return read_recorded(from, slot.fingerprint_address, kResumeFingerprint, partial,
                       [&](hid_t loc, const std::string& self) { return read_string_dataset(loc, self, partial, nullptr); });
}

void send_string(int out, const std::string& s) {
  const auto size = static_cast<uint32_t>(s.size());
  send_to_parent(out, &size, sizeof size);
  send_to_parent(out, s.data(), s.size());
}

std::vector<std::string> received_strings(const std::string& bytes) {
  std::vector<std::string> out;
  for (size_t at = 0; bytes.size() - at >= sizeof(uint32_t);) {
    uint32_t size;
    std::memcpy(&size, bytes.data() + at, sizeof size);
    at += sizeof size;
    out.push_back(bytes.substr(at, size));
    at += size;
  }
  return out;
}

// Runs `body` on the partial file opened read-only in a contained child
// (HDF5 never parses the file of a killed run in this process), its
// end-of-allocation mark raised to its size first: objects a killed run
// wrote before it updated the mark read as damaged otherwise. The time
// limit grows with the file, which a resume copies. The caller holds the
// HDF5 lock.
std::string with_partial_contained(const std::string& partial, int64_t bytes,
                                   const std::function<void(hid_t file, int out)>& body) {
  ContainmentLimits limits;
  limits.seconds += static_cast<double>(bytes) / 20e6;
  return run_contained(partial, "its resume record", limits, [&](int out) {
    try {
      // Read-only, and without HDF5's own lock: PartialFileLock says who
      // writes, and a test may look into the file of a run it has stopped.
      const H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
      H5Pset_file_locking(fapl.get(), false, true);
      const hid_t id = H5Fopen(partial.c_str(), H5F_ACC_RDONLY, fapl.get());
      if (id < 0) end_if_out_of_memory(out);
      const H5Handle file = checked_h5(id, partial, "cannot open the HDF5 file, it is truncated or damaged",
                                       ErrorCategory::input);
      check_h5(H5Fincrement_filesize(file.get(), 0), partial, "cannot mark the file's end", ErrorCategory::input);
      body(file.get(), out);
    } catch (const Error& e) {
      std::string_view message = e.what();
      if (message.starts_with(partial + ": ")) message.remove_prefix(partial.size() + 2);
      end_contained(out, ContainedExit::refused, std::string(message));
    }
  });
}

// Right before the rename: the file holds no record, as one another
// import is still writing would.
void check_holds_no_record(const std::string& file, const std::string& path) {
  const Descriptor fd = open_partial(file, O_RDONLY);
  bool holds = !read_record_slots(fd.get(), path).blank;
  if (!holds) {
    const H5Handle f = checked_h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path,
                                  "cannot open '" + file + "' to check it before the rename");
    holds = has_link(f.get(), kResumeGroupName);
  }
  if (holds)
    throw OutputError(path + ": not committed: '" + file +
                      "' still holds a resume record (another import is writing it)");
}

}  // namespace

void CorpusWriter::Impl::write_record(int64_t done) {
  const auto address = [&](const std::string& name) {
    auto [it, added] = addresses.try_emplace(name, 0);
    if (added) it->second = address_of(file.get(), name, path);
    return it->second;
  };
  RecordSlot slot{++generation, done, address(kResumeFingerprint), {}};
  slot.datasets.push_back({kJointsCount, static_cast<uint64_t>(written), address("joints")});
  for (const std::string& name : grown) slot.datasets.push_back({name, on_disk.at(name), address(name)});
  write_record_slot(record_fd, slot, path);
}

void CorpusWriter::Impl::sync() {
  check_h5(H5Fflush(file.get(), H5F_SCOPE_LOCAL), path, "cannot flush the partial file");
  sync_to_disk(file_path, path);
}

// The record goes first: from then on a kill restarts the import (the
// file is whole but nothing says which import it is), never resumes a file
// half committed.
void CorpusWriter::Impl::finish_resumable() {
  write_tables();
  sync();
  clear_record_slots(record_fd, path);
  check_h5(H5Ldelete(file.get(), kResumeGroupName, H5P_DEFAULT), path, "cannot remove the resume record");
  check_h5(H5Fclose(file.release()), path, "cannot finish writing the file");
  check_holds_no_record(file_path, path);
}

std::unique_ptr<CorpusWriter::Impl> CorpusWriter::Impl::start_resumable(
    const std::string& path, const std::string& file, const CorpusHeader& header, bool force,
    const std::vector<std::string>& fingerprint, const CorpusLayout& layout) {
  check_header(path, header);
  check_layout(path, layout);
  if (layout.total_frames >= 0) throw Error(path + ": a resumable corpus grows, it has no size up front");
  auto impl = std::make_unique<Impl>(path, header, force, layout, true);
  impl->file_path = file;
  std::error_code ec;
  std::filesystem::remove(file, ec);
  Hdf5Lock lock;
  impl->file = create_hdf5_file(file, path, kResumeUserBlockBytes);
  // The fingerprint first: what every later checkpoint needs is written
  // before anything that grows.
  create_groups_of(impl->file.get(), kResumeFingerprint, path);
  write_string_dataset(impl->file.get(), kResumeFingerprint, fingerprint, path);
  impl->joints = create_joints(impl->file.get(), layout, header.num_joints, path);
  write_root_attributes(impl->file.get(), header, path);
  impl->record_fd = ::open(file.c_str(), O_RDWR | O_CLOEXEC);
  if (impl->record_fd < 0)
    throw OutputError(path + ": cannot open '" + file + "' for its resume record (" + std::strerror(errno) + ")");
  return impl;
}

void CorpusWriter::Impl::copy_recorded(hid_t from, const RecordSlot& slot, const std::string& partial, int64_t bytes) {
  const auto dataset = [&](const std::string& name) -> const RecordedDataset& {
    const RecordedDataset* d = recorded(slot, name);
    if (!d) no_whole_record(partial);
    return *d;
  };
  const auto strings = [&](const RecordedDataset& d) {
    return read_recorded(from, d.address, d.name, partial, [&](hid_t loc, const std::string& self) {
      return read_string_dataset_head(loc, self, d.count, partial);
    });
  };
  const auto numbers = [&]<class T>(const RecordedDataset& d, hid_t mem_type, T) {
    return read_recorded(from, d.address, d.name, partial, [&](hid_t loc, const std::string& self) {
      return read_numbers_head<T>(loc, self, d.count, mem_type, partial);
    });
  };
  const RecordedDataset& joints_record = dataset(kJointsCount);
  const uint64_t frames = joints_record.count;
  read_recorded(from, joints_record.address, "joints", partial, [&](hid_t source, const std::string&) {
    check_joints_extent(partial, source, frames, bytes);
    const H5Handle file_space(H5Dget_space(source));
    std::vector<float> block;
    for (uint64_t at = 0; at < frames;) {
      const hsize_t start[3] = {at, 0, 0};
      const hsize_t size[3] = {std::min<uint64_t>(frames - at, static_cast<uint64_t>(layout.chunk_frames)),
                               static_cast<hsize_t>(header.num_joints), 3};
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr);
      const H5Handle mem_space(H5Screate_simple(3, size, nullptr));
      block.resize(size[0] * frame_floats());
      check_h5(H5Dread(source, H5T_NATIVE_FLOAT, mem_space.get(), file_space.get(), H5P_DEFAULT, block.data()),
               partial, "cannot read dataset '/joints' frames " + std::to_string(at), ErrorCategory::input);
      buffer_frames(block);
      at += size[0];
    }
    flush();
    return 0;
  });
  offsets = numbers(dataset("offsets"), H5T_NATIVE_INT64, int64_t{});
  names = strings(dataset("names"));
  check_sequence_offsets(partial, offsets, names, static_cast<int64_t>(frames), "/joints", 2);
  const size_t n = names.size();
  any_text = recorded(slot, "texts") != nullptr;
  texts = any_text ? strings(dataset("texts")) : std::vector<std::string>(n);
  any_fps = recorded(slot, "fps") != nullptr;
  fps = any_fps ? numbers(dataset("fps"), H5T_NATIVE_DOUBLE, double{}) : std::vector<double>(n, header.fps);
  check_entry_count(partial, "/texts", texts.size(), n);
  check_entry_count(partial, "/fps", fps.size(), n);
  for (const RecordedDataset& d : slot.datasets)
    if (!is_corpus_dataset(d.name.substr(0, d.name.find('/'))) && d.name != kJointsCount)
      added.emplace_back(d.name, strings(d));
  write_tables();
  sync();
  write_record(slot.done);
  joints.reset();
  check_h5(H5Fclose(file.release()), path, "cannot finish writing '" + file_path + "'");
}

CorpusWriter CorpusWriter::create_resumable(const std::string& path, const CorpusHeader& header, bool force,
                                            std::vector<std::string> fingerprint, const CorpusLayout& layout) {
  CorpusWriter writer(Impl::start_resumable(path, partial_path(path), header, force, fingerprint, layout));
  writer.checkpoint(0);
  return writer;
}

std::string resumed_copy_path(const std::string& final_path) {
  const std::filesystem::path final(final_path);
  return (final.parent_path() / ("." + final.filename().string() + ".copy")).string();
}

// The killed run's file is never written again: a contained child copies
// what its record counts into a new file, which then replaces it whole
// (HDF5 rewrites its metadata in place, so a file cut back in place would
// depend on every structure the killed run was changing).
CorpusWriter CorpusWriter::reopen_resumable(const std::string& path, bool force) {
  const std::string partial = partial_path(path), copy = resumed_copy_path(path);
  Hdf5Lock lock;
  {
    const Descriptor old = open_partial(partial, O_RDONLY);
    const std::optional<RecordSlot> slot = read_record_slots(old.get(), partial).newest;
    if (!slot) no_whole_record(partial);
    const int64_t bytes = file_bytes(old.get());
    try {
      with_partial_contained(partial, bytes, [&](hid_t from, int) {
        const std::vector<std::string> fingerprint = recorded_fingerprint(from, *slot, partial);
        const RecordedDataset* joints = recorded(*slot, kJointsCount);
        if (!joints) no_whole_record(partial);
        const auto [header, layout] = read_recorded(from, joints->address, "joints", partial, [&](hid_t d, const std::string&) {
          return partial_header(from, d, partial);
        });
        Impl::start_resumable(path, copy, header, true, fingerprint, layout)->copy_recorded(from, *slot, partial, bytes);
      });
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove(copy, ec);
      throw;
    }
  }
  sync_to_disk(copy, path);
  if (::rename(copy.c_str(), partial.c_str()) != 0)
    throw OutputError(path + ": cannot replace '" + partial + "' with its resumed copy (" + std::strerror(errno) + ")");
  const std::filesystem::path folder = std::filesystem::path(partial).parent_path();
  sync_to_disk(folder.empty() ? "." : folder.string(), path);

  Descriptor fd = open_partial(partial, O_RDWR);
  const std::optional<RecordSlot> slot = read_record_slots(fd.get(), partial).newest;
  if (!slot) no_whole_record(partial);
  open_hdf5_file(partial, /*keep_strings=*/false);  // the probe of any HDF5 input, though kpe just wrote it; its strings are read again below
  H5Handle file = checked_h5(H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), partial,
                             "cannot open the partial file for writing", ErrorCategory::input);
  const hid_t f = file.get();
  H5Handle joints = checked_h5(H5Dopen2(f, "joints", H5P_DEFAULT), partial, "cannot open dataset '/joints'",
                               ErrorCategory::input);
  const auto [header, layout] = partial_header(f, joints.get(), partial);
  auto impl = std::make_unique<Impl>(path, header, force, layout, true);
  Impl& w = *impl;
  w.file = std::move(file);
  w.joints = std::move(joints);
  w.offsets = read_int64_dataset(f, "offsets", partial);
  w.names = read_string_dataset(f, "names", partial, nullptr);
  const size_t n = w.names.size();
  w.any_text = has_link(f, "texts");
  w.texts = w.any_text ? read_string_dataset(f, "texts", partial, nullptr) : std::vector<std::string>(n);
  w.any_fps = has_link(f, "fps");
  w.fps = w.any_fps ? read_float64_dataset(f, "fps", partial) : std::vector<double>(n, header.fps);
  for (const std::string& name : added_dataset_names(f, kResumeGroupName))
    w.added.emplace_back(name, read_string_dataset(f, name, partial, nullptr));
  w.written = static_cast<int64_t>(dataset_shape(w.joints.get())[0]);
  check_sequence_offsets(partial, w.offsets, w.names, w.written, "/joints", 2);
  for (const RecordedDataset& d : slot->datasets) {
    if (d.name == kJointsCount) continue;
    w.grown.push_back(d.name);
    w.on_disk[d.name] = d.count;
  }
  w.record_fd = fd.release();
  w.generation = slot->generation;
  return CorpusWriter(std::move(impl));
}

void CorpusWriter::checkpoint(int64_t done) {
  Impl& w = *impl_;
  if (!w.resumable) throw Error(w.path + ": checkpoint of a writer that is not resumable");
  if (w.committed) throw Error(w.path + ": checkpoint after commit");
  Hdf5Lock lock;
  w.flush();
  w.write_tables();
  w.sync();
  w.write_record(done);
}

std::optional<ResumeRecord> read_resume_record(const std::string& path) {
  const std::string partial = partial_path(path);
  std::error_code ec;
  if (!std::filesystem::exists(partial, ec)) return std::nullopt;
  Hdf5Lock lock;
  const Descriptor fd = open_partial(partial, O_RDONLY);
  const RecordSlots slots = read_record_slots(fd.get(), partial);
  ResumeRecord record;
  if (!slots.newest) {
    if (slots.blank) return record;  // interrupted before its first whole checkpoint: nothing to keep
    no_whole_record(partial);
  }
  record.fingerprint = received_strings(with_partial_contained(partial, file_bytes(fd.get()), [&](hid_t f, int out) {
    for (const std::string& line : recorded_fingerprint(f, *slots.newest, partial)) send_string(out, line);
  }));
  record.done = slots.newest->done;
  return record;
}

}  // namespace kpe
