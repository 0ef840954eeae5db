// Writing a corpus (the layout of corpus_file.h) one sequence at a time, for
// importers that turn many source files into one corpus without holding it
// in memory.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "host/hdf5/resumable_import_record.h"

namespace kpe {

// Root attributes, and the joints per frame of every sequence.
struct CorpusHeader {
  std::string skeleton;       // an engine skeleton name
  int num_joints = 0;         // J
  double fps = 30.0;          // of every sequence appended without its own rate
  std::string up_axis = "z";  // "z" or "y"
  std::string units = "m";    // "m", "cm", "mm" or "in"
};

// How /joints is stored.
struct CorpusLayout {
  // Frames per /joints chunk, and the most frames the writer buffers.
  int64_t chunk_frames = 4096;
  // > 0: chunks deflated at this zlib level.
  int gzip_level = 0;
  // When the caller knows the total frames up front (>= 0), /joints is
  // created at its final size: contiguous unless gzip_level > 0, the fastest
  // layout to read. Otherwise it is chunked and grows as sequences come.
  int64_t total_frames = -1;
};

// Writes one corpus file atomically (see AtomicOutput): the file appears
// whole on commit(), and a writer destroyed without commit() leaves nothing.
// Memory: at most chunk_frames frames of joints, plus the names, texts,
// rates, offsets and added string datasets (small, written on commit).
//
// A resumable writer (create_resumable, reopen_resumable) writes PATH.partial
// instead, which each checkpoint() leaves a valid corpus (with the added
// datasets so far and a resume record) synced to disk,
// and which stays when the writer is destroyed without commit(); a
// reopened file is cut back to its last whole checkpoint (see
// resumable_import_record.h). commit() removes the record, checks that the
// file holds none, and renames it into place.
class CorpusWriter {
 public:
  // Checks the header as CorpusReader::open would (InputError) and that the
  // output can be written (OutputError; an existing file is kept unless
  // `force`), then creates the temporary file.
  CorpusWriter(const std::string& path, const CorpusHeader& header, bool force,
               const CorpusLayout& layout = {});
  ~CorpusWriter();
  // A resumable writer starting PATH.partial, replacing one there (the
  // caller has found nothing in it to keep), with `fingerprint` as its
  // record's lines and 0 items done.
  static CorpusWriter create_resumable(const std::string& path, const CorpusHeader& header, bool force,
                                       std::vector<std::string> fingerprint, const CorpusLayout& layout = {});
  // A resumable writer continuing PATH.partial as its last whole checkpoint
  // left it: the header, sequences, frames and added datasets it holds.
  static CorpusWriter reopen_resumable(const std::string& path, bool force);
  CorpusWriter(CorpusWriter&&) noexcept;
  CorpusWriter& operator=(CorpusWriter&&) noexcept;

  // Appends one sequence of joints [T, J, 3]. It is checked first as a
  // reader would check it (T >= 2, also at 30 fps; finite coordinates; a
  // whole number of frames of J joints; fps > 0 and finite), with an
  // InputError "PATH: sequence 'NAME' ...". A refused sequence leaves the
  // writer as it was, so an importer may skip it and go on. A sequence with
  // its own `fps` makes the file carry /fps (the others get the header's
  // rate); one with a `text` makes it carry /texts (the others get "").
  void append(const std::string& name, std::span<const float> joints,
              std::optional<double> fps = std::nullopt,
              std::optional<std::string> text = std::nullopt);

  // A string dataset [K] written beside the corpus on commit, for what an
  // importer records about its sources (`kpe import` writes
  // /import_errors/names and /import_errors/reasons). `name` is a path
  // relative to the root whose groups are created as needed; it may not be
  // one of the corpus's own datasets (kpe::Error).
  void add_string_dataset(const std::string& name, std::vector<std::string> values);
  // Adds the dataset, or gives an added one new values. The dataset of a
  // resumable writer may only grow (its earlier values kept): checkpoints
  // write the values added since the last one.
  void set_string_dataset(const std::string& name, std::vector<std::string> values);
  // The values of an added dataset (those a reopened file holds included);
  // empty when there is none.
  std::vector<std::string> string_dataset(const std::string& name) const;

  // Resumable writers: writes the buffered frames, the per-sequence and added
  // datasets and `done` (the caller's items in the file), then syncs the file
  // to disk.
  void checkpoint(int64_t done);

  // Writes the buffered frames, /offsets, /names, /texts and /fps if any
  // sequence had them, and the root attributes, closes the file and renames
  // it into place.
  void commit();

  const CorpusHeader& header() const;
  std::span<const std::string> names() const;
  std::span<const std::string> texts() const;  // "" for a sequence without one
  int64_t sequences() const;
  int64_t frames() const;           // appended so far
  int64_t buffered_frames() const;  // appended but not yet written; <= chunk_frames()
  int64_t chunk_frames() const;

 private:
  struct Impl;
  explicit CorpusWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace kpe
