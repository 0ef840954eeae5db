// Frames of a /joints stored in gzip chunks, inflated on the thread pool.
// HDF5 inflates the chunks a read touches one after another on the thread
// that holds its lock, which makes a gzip /joints several times slower to
// read than a contiguous one. This reader asks HDF5 only where each chunk
// is stored, reads its compressed bytes from the file itself with pread
// (H5Dread_chunk of HDF5 1.10 copies a large chunk through its own buffers
// in small pieces: 1.6 s for 180 MB that pread takes in 0.04 s) and
// inflates them with libdeflate in parallel, straight into the frames they
// hold; the chunk a read ends inside is kept inflated for the next
// read, which starts there when batches follow each other, and the chunk
// after it is inflated ahead, in the background on the pool, so that a
// reader going through the chunks in order inflates on a second core while
// its batches are used.
#pragma once

#include <hdf5.h>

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
  // float32 in chunks of whole frames ([C, J, 3]) with deflate as its only
  // filter, in a file opened with HDF5's default (sec2) driver, whose file
  // descriptor the reader reads through a duplicate of; other layouts are
  // for H5Dread. `context` names the file in errors.
  static std::unique_ptr<DeflateChunkReader> open(hid_t dataset, const std::string& context);

  // Waits for the chunk being inflated ahead; closes the descriptor.
  ~DeflateChunkReader();
  DeflateChunkReader(const DeflateChunkReader&) = delete;
  DeflateChunkReader& operator=(const DeflateChunkReader&) = delete;

  // Frames [first, first + count) into `out` ([count, J, 3] floats). A
  // chunk that does not inflate to its size is an InputError naming it;
  // chunks never written read as the fill value, as HDF5 reads them. The
  // chunk inflated ahead goes on on `pool` after the call returns: the pool
  // must outlive the reader or be destroyed first (which finishes it), and
  // read() must not be called from a task of the pool.
  void read(int64_t first, int64_t count, float* out, ThreadPool& pool);

  // Bytes of one inflated chunk. The reader holds two between reads (the
  // kept and the next), and the compressed bytes of the most chunks one
  // read covered (their buffers kept for the next reads).
  int64_t chunk_bytes() const { return chunk_frames_ * frame_floats_ * static_cast<int64_t>(sizeof(float)); }

 private:
  struct Chunk;
  DeflateChunkReader(hid_t dataset, const std::string& context, int fd, uint64_t base, int64_t chunk_frames,
                     int64_t frame_floats, int64_t chunks, float fill);
  // The stored bytes of chunk k: its place from HDF5 under the lock, its
  // bytes from the file with pread.
  std::shared_ptr<Chunk> load(int64_t k);
  // Keeps a chunk done with, and its buffers, for a later load: fresh
  // buffers come from the kernel, whose page faults cost more than the
  // inflate (see huge_page_buffer.h).
  void recycle(const std::shared_ptr<Chunk>& chunk);
  // Inflates `chunk` into `target` (chunk_bytes()); InputError when damaged.
  void inflate(Chunk& chunk, float* target) const;

  hid_t dataset_;
  std::string context_;
  int fd_;          // a duplicate of the file's descriptor
  uint64_t base_;   // where HDF5's addresses start in the file (after a user block)
  int64_t chunk_frames_, frame_floats_, chunks_;
  float fill_;
  HugePageBuffer kept_;  // the last chunk read ends inside, inflated
  int64_t kept_chunk_ = -1;
  std::shared_ptr<Chunk> ahead_;  // the chunk after it, inflating on the pool
  // Chunks done with, their buffers kept: no more than one read took at
  // once, with the one ahead.
  std::vector<std::shared_ptr<Chunk>> spare_;
  std::future<void> ahead_done_;
};

}  // namespace kpe
