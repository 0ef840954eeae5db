// Frames of a /joints stored in gzip chunks, inflated on the thread pool.
// HDF5 inflates the chunks a read touches one after another on the thread
// that holds its lock, with zlib, which makes a gzip /joints several times
// slower to read than a contiguous one. This reader asks HDF5 only where
// each chunk is stored, reads the compressed bytes from the file itself
// with pread (H5Dread_chunk of HDF5 1.10 copies a large chunk through its
// own buffers in small pieces: 1.6 s for 180 MB that pread takes in
// 0.04 s), and inflates them with libdeflate in parallel, undoing HDF5's
// byte shuffle where the file has one, into the frames they hold.
//
// It works in rows of chunks: all the chunks across the joints and
// coordinates of one range of frames (one chunk when chunks hold whole
// frames; 51 for h5py's default chunks of a 17-joint /joints, one joint
// coordinate each). The row a read ends inside is kept inflated for the
// next read, which starts there when batches follow each other, and the
// row after it is inflated ahead, in the background on the pool, so that a
// reader going through the rows in order inflates on other cores while its
// batches are used.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "engine/base/huge_page_buffer.h"
#include "engine/base/thread_pool.h"

namespace kpe {

class DeflateChunkReader {
 public:
  // A reader of `dataset` ([F, J, 3]), or null unless it is stored as
  // float32 in chunks with deflate as its last filter and at most HDF5's
  // shuffle before it, in a file opened with HDF5's default (sec2) driver,
  // whose file descriptor the reader reads through a duplicate of; other
  // layouts are for H5Dread. `context` names the file in errors.
  static std::unique_ptr<DeflateChunkReader> open(hid_t dataset, const std::string& context);

  // Waits for the row being inflated ahead; closes the descriptor.
  ~DeflateChunkReader();
  DeflateChunkReader(const DeflateChunkReader&) = delete;
  DeflateChunkReader& operator=(const DeflateChunkReader&) = delete;

  // Frames [first, first + count) into `out` ([count, J, 3] floats). A
  // chunk that does not inflate to its size is an InputError naming it;
  // chunks never written read as the fill value, as HDF5 reads them. The
  // row inflated ahead goes on on `pool` after the call returns: the pool
  // must outlive the reader or be destroyed first (which finishes it), and
  // read() must not be called from a task of the pool.
  void read(int64_t first, int64_t count, float* out, ThreadPool& pool);

  // Bytes of one inflated row of chunks. The reader holds two between
  // reads (the kept and the next), and the compressed bytes of the most
  // rows one read covered (their buffers kept for the next reads).
  int64_t row_bytes() const { return chunk_[0] * frame_floats_ * static_cast<int64_t>(sizeof(float)); }

 private:
  struct Row;
  struct Job;
  DeflateChunkReader(hid_t dataset, const std::string& context, int fd, uint64_t file_size, uint64_t base,
                     const int64_t shape[3], const int64_t chunk[3], bool shuffled, float fill);
  // Frames of row r inside the dataset: C, but fewer in the last row.
  int64_t row_frames(int64_t r) const { return std::min(chunk_[0], shape_[0] - r * chunk_[0]); }
  // The stored bytes of row r: where its chunks are from HDF5 under the
  // lock, their bytes from the file with pread. Reuses a spare row.
  std::shared_ptr<Row> load(int64_t r);
  // Inflates chunk `c` of `row` into `target` (the row's frames inside the
  // dataset, [row_frames, J, 3]); InputError when damaged.
  void inflate(const Row& row, size_t c, float* target) const;
  // Inflates all of `jobs` on `pool`.
  void inflate_all(const std::vector<Job>& jobs, ThreadPool& pool) const;
  // Keeps a row done with, and its buffers, for a later load: fresh
  // buffers come from the kernel, whose page faults cost more than the
  // inflate (see huge_page_buffer.h).
  void recycle(const std::shared_ptr<Row>& row);

  hid_t dataset_;
  std::string context_;
  int fd_;         // a duplicate of the file's descriptor
  uint64_t file_size_;  // when opened: no chunk is stored past it
  uint64_t base_;  // where HDF5's addresses start in the file (after a user block)
  int64_t shape_[3], chunk_[3];
  int64_t frame_floats_;      // J * 3
  int64_t chunks_per_row_;    // across the joints and coordinates
  int64_t rows_;
  bool shuffled_;  // the filters are shuffle then deflate, not deflate alone
  float fill_;
  HugePageBuffer kept_;  // the row the last read ends inside, inflated
  int64_t kept_row_ = -1;
  HugePageBuffer first_part_;  // a row a read starts inside, not the kept one
  std::shared_ptr<Row> ahead_;  // the row after it, inflating on the pool
  std::future<void> ahead_done_;
  // Rows done with, their buffers kept: no more than one read took at
  // once, with the one ahead.
  std::vector<std::shared_ptr<Row>> spare_;
};

}  // namespace kpe
