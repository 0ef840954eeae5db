// The inside of CorpusWriter, shared by corpus_writer.cpp (the writer) and
// resumable_import_record.cpp (the resumable writer's checkpoints, reopening
// and record). Not for other users.
#pragma once

#include <unistd.h>

#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/resume_record_slots.h"

namespace kpe {

using StringDatasets = std::vector<std::pair<std::string, std::vector<std::string>>>;

// Whether a top-level name is one of the corpus's own datasets.
bool is_corpus_dataset(const std::string& top);
// Checks the header as CorpusReader::open would (InputError).
void check_header(const std::string& path, const CorpusHeader& header);
void check_layout(const std::string& path, const CorpusLayout& layout);
H5Handle create_joints(hid_t file, const CorpusLayout& layout, int num_joints, const std::string& context);
// The groups on the way to a dataset at `name` below the root.
void create_groups_of(hid_t file, const std::string& name, const std::string& path);
void write_root_attributes(hid_t f, const CorpusHeader& header, const std::string& path);
// The datasets below the root that are neither the corpus's nor in
// `skipped_group`: those an importer added.
std::vector<std::string> added_dataset_names(hid_t file, const std::string& skipped_group);

struct CorpusWriter::Impl {
  Impl(const std::string& path, const CorpusHeader& header, bool force, const CorpusLayout& layout,
       bool resumable)
      : path(path), header(header), layout(layout), output(path, force, resumable), file_path(output.temp_path()),
        resumable(resumable) {
    buffer.reserve(static_cast<size_t>(layout.chunk_frames) * frame_floats());
  }
  ~Impl() {
    if (record_fd >= 0) ::close(record_fd);
  }

  std::string path;
  CorpusHeader header;
  CorpusLayout layout;
  // Declared before the handles: they close before the temporary file of an
  // uncommitted output is removed.
  AtomicOutput output;
  std::string file_path;  // the file written: output's, or the copy a resumed import makes
  H5Handle file, joints;
  std::vector<float> buffer;  // [buffered frames, J, 3], at most layout.chunk_frames frames
  int64_t written = 0;        // frames in /joints
  std::vector<int64_t> offsets{0};
  std::vector<std::string> names, texts;
  std::vector<double> fps;
  StringDatasets added;
  bool any_text = false, any_fps = false, committed = false;
  bool resumable;
  // Resumable: the values each grown dataset holds in the file, the
  // datasets in the order they first appeared, the descriptor the record is
  // written through (see resume_record_slots.h) and the generation of the
  // last record written.
  std::map<std::string, hsize_t> on_disk;
  std::vector<std::string> grown;
  std::map<std::string, uint64_t> addresses;  // of the objects the record names
  int record_fd = -1;
  uint64_t generation = 0;

  size_t frame_floats() const { return static_cast<size_t>(header.num_joints) * 3; }
  int64_t buffered() const { return static_cast<int64_t>(buffer.size() / frame_floats()); }
  void check_sequence(const std::string& name, std::span<const float> joints, double rate) const;
  void buffer_frames(std::span<const float> joints);
  void flush();
  void grow(const std::string& name, hid_t file_type, hid_t mem_type, const void* data, hsize_t count);
  void grow(const std::string& name, std::span<const std::string> values);
  void write_tables();
  // resumable_import_record.cpp
  // A resumable writer of `file` with its fingerprint and no record yet.
  static std::unique_ptr<Impl> start_resumable(const std::string& path, const std::string& file,
                                               const CorpusHeader& header, bool force,
                                               const std::vector<std::string>& fingerprint,
                                               const CorpusLayout& layout);
  // Writes what `slot` counts of the file `from` (PARTIAL, of `bytes`
  // bytes) and the record of it.
  void copy_recorded(hid_t from, const RecordSlot& slot, const std::string& partial, int64_t bytes);
  void write_record(int64_t done);
  void sync();
  void finish_resumable();
};

}  // namespace kpe
