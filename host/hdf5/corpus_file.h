// Corpus files: source motion of many sequences in one HDF5 file, as
// importers and h5py scripts write it.
//
// Layout:
//   /joints   float32 or float64 [F, J, 3]   all sequences' frames, concatenated
//   /offsets  any integer type [N + 1]       sequence n is frames offsets[n] .. offsets[n+1]-1
//   /names    strings [N]                    variable (h5py's default) or fixed length
//   /texts    strings [N]                    optional
//   /fps      any number type [N]            optional: each sequence's frame rate,
//                                            overriding the root attribute fps
//   root attributes: skeleton (string, an engine skeleton name), fps (int or
//   float), up_axis ("z" default, or "y"), units ("m" default, "cm", "mm", "in")
//
// Every problem found in a file is an InputError.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/motion/conform.h"
#include "engine/motion/motion.h"
#include "engine/motion/skeleton.h"
#include "host/pipeline/batch_plan.h"

namespace kpe {

struct CorpusData;

// Reads a corpus file, checked whole on open, in batches of sequences.
class CorpusReader {
 public:
  // Checks that the file is readable HDF5, that every required dataset and
  // attribute is there with the right shape and type, that the skeleton
  // accepts J joints, that offsets run from 0 to F giving every sequence
  // at least 2 frames (also at 30 fps) and that /fps, if present, holds N
  // positive rates. Errors name the file and the item.
  static CorpusReader open(const std::string& path);
  ~CorpusReader();
  CorpusReader(CorpusReader&&) noexcept;
  CorpusReader& operator=(CorpusReader&&) noexcept;

  const std::string& path() const;
  const Skeleton& skeleton() const;
  // Up axis and units of every sequence; fps is the root attribute, the rate
  // of every sequence unless the file has /fps (then see sequence_format).
  const SourceFormat& format() const;
  // [N] rates from /fps, or empty when every sequence is at format().fps.
  const std::vector<double>& sequence_fps() const;
  // The format of sequence n, at its own rate: what read() conforms it from.
  SourceFormat sequence_format(int64_t n) const;
  // The highest rate of any sequence: the most source frames per 30 fps
  // frame, for sizing the memory of a batch (format().fps without /fps).
  double max_fps() const;
  // Bytes a batch read holds per KP frame: its source frames (at max_fps)
  // and its KP-form joints. Callers add what they make of each frame.
  double read_bytes_per_kp_frame() const;
  int num_joints() const;  // J
  int64_t sequences() const;
  int64_t source_frames() const;  // F
  const std::vector<std::string>& names() const;
  const std::vector<std::string>& texts() const;  // empty when the file has no /texts
  const std::vector<int64_t>& source_offsets() const;  // [N + 1], as in the file

  // Frames of sequences first .. first+count-1 after conforming to 30 fps,
  // so callers can size batches before reading.
  int64_t kp_frames(int64_t first, int64_t count) const;
  // Frames of each sequence at 30 fps (open() refused the file if any is
  // below 2).
  const std::vector<int64_t>& kp_lengths() const;

  // Sequences first .. first+count-1 in KP form (17 KP joints, metres, z up,
  // 30 fps), offsets relative to the batch. One read of their frame range,
  // then the sequences (in pieces of up to 4,096 KP frames, at any rate)
  // are checked and conformed in parallel on `pool` (a gzip /joints is
  // inflated on it too, see chunk_cache_bytes); error "FILE: sequence
  // 'NAME' frame K joint J: non-finite coordinate" (or one beyond
  // kMaxCoordinateMetres), for the first bad sequence in order.
  MotionBatch read(int64_t first, int64_t count, ThreadPool& pool) const;
  // The same into `batch`, reusing its storage (bulk runs recycle batches
  // instead of allocating and page-faulting fresh memory for each).
  void read_into(int64_t first, int64_t count, MotionBatch& batch, ThreadPool& pool) const;
  // The batch `range` of plan_split_batches, with its halo frames: a split
  // first (last) sequence is read from KP frame range.begin - 1 (to
  // range.end, inclusive), the neighbour its frame next to the split needs.
  // Only the source frames those KP frames interpolate between are read,
  // so a batch costs the same memory whatever the length of its sequences.
  void read_into(const SequenceRange& range, MotionBatch& batch, ThreadPool& pool) const;
  // Sequence n as the file stores it ([frames, J, 3] float32 in its own
  // units, axes and rate, every coordinate checked as read() checks it):
  // what an exporter writes out, one sequence in memory at a time.
  std::vector<float> read_source(int64_t n) const;

  // Bytes of the chunk cache of a chunked /joints: one row of chunks (every
  // chunk across the joints and coordinates of a range of frames). HDF5
  // reads a batch's chunks in order, so the row a batch ends inside is the
  // one left in the cache, still inflated when the next batch starts there:
  // every chunk is inflated once. A float32 gzip /joints (any chunk shape,
  // shuffled or not) is read by DeflateChunkReader instead, which holds two
  // rows of chunks: the one kept and the next, inflated ahead on the pool
  // (see deflate_chunk_reader.h). 0 for a contiguous
  // /joints. A whole chunk is inflated to read any part of it, so this
  // memory is spent even when chunks are larger than a batch (see
  // batch_memory).
  int64_t chunk_cache_bytes() const;

 private:
  struct Impl;
  explicit CorpusReader(std::unique_ptr<Impl> impl);
  friend CorpusData read_corpus(const std::string& path);
  std::unique_ptr<Impl> impl_;
};

struct CorpusData {
  std::string skeleton;
  double fps = 30.0;
  std::string up_axis = "z";  // "z" or "y"
  std::string units = "m";    // "m", "cm", "mm" or "in"
  int num_joints = 0;         // J
  std::vector<float> joints;  // [F, J, 3]
  std::vector<int64_t> offsets{0};  // [N + 1]
  std::vector<std::string> names;   // [N]
  std::vector<std::string> texts;   // empty, or [N]
  std::vector<double> sequence_fps; // empty, or [N] written as /fps
};

// Writes a corpus file atomically, with the checks, /joints layouts and
// attribute code of CorpusWriter (defined in corpus_writer.cpp). The
// structure of the data (header, offsets, names, texts, rates) is checked as
// CorpusReader::open would before any of it is written; coordinates are not
// (CorpusWriter::append checks those), so tests can build the bad corpora the
// reader must refuse. /joints is stored contiguous and uncompressed unless
// gzip_level > 0 (chunks of `chunk_frames` frames, zlib at that level):
// reading speed matters more than size for corpora, and HDF5 inflates on
// one thread.
void write_corpus(const std::string& path, const CorpusData& data, bool force, int gzip_level = 0,
                  int64_t chunk_frames = 4096);

// A whole corpus file as it is stored (source joints, not conformed), for
// callers that hand the data on (kpe.read_corpus in Python).
CorpusData read_corpus(const std::string& path);

// A batch already in KP form (kp17, 30 fps, metres, z up) as corpus data.
CorpusData corpus_data_of(const MotionBatch& batch);

}  // namespace kpe
