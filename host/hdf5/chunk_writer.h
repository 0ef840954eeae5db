// Writes whole chunks of row-chunked datasets from a small pool of threads:
// each thread runs the filter stages of one chunk (the slow part, which
// HDF5 would run on a single thread) outside the HDF5 lock, then takes the
// lock only to store the finished bytes with H5Dwrite_chunk.
#pragma once

#include <hdf5.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace kpe {

// Turns the raw bytes of one whole chunk into the bytes HDF5 stores for it
// (the dataset's filter pipeline, run by hand). It may take the storage of
// `raw` (an unfiltered dataset stores the raw bytes as they are).
using ChunkEncoder = std::function<std::vector<uint8_t>(std::vector<uint8_t>& raw)>;

// One dataset of shape [rows, width] chunked by [chunk_rows, width].
struct ChunkTarget {
  hid_t dataset;  // not owned; must outlive the writer
  size_t chunk_bytes;  // raw bytes of one whole chunk
  ChunkEncoder encode;
};

class ParallelChunkWriter {
 public:
  // `growable`: the datasets start smaller than the data and are extended
  // (H5Dset_extent) as chunks arrive. `context` (the file) prefixes errors.
  ParallelChunkWriter(std::vector<ChunkTarget> targets, int64_t chunk_rows, int64_t width,
                      bool growable, int threads, std::string context);
  // Stops the threads; chunks not yet written are dropped.
  ~ParallelChunkWriter();
  ParallelChunkWriter(const ParallelChunkWriter&) = delete;
  ParallelChunkWriter& operator=(const ParallelChunkWriter&) = delete;

  // A buffer of targets[t].chunk_bytes for the raw data of a chunk, reused
  // from a stored chunk when one is free (then its contents are stale):
  // fresh memory costs a zero fill and page faults per chunk.
  std::vector<uint8_t> take_buffer(size_t t);

  // Queues chunk `index` holding `rows` rows: raw[t] is the full-chunk raw
  // data for targets[t], rows past `rows` holding the fill value. Blocks
  // while the queue is full; rethrows the first error of a thread. The
  // caller must not hold the HDF5 lock.
  void submit(int64_t index, int64_t rows, std::vector<std::vector<uint8_t>> raw);
  // Waits until every queued chunk is stored; rethrows a thread's error.
  void finish();

 private:
  struct Job {
    int64_t index;
    int64_t rows;
    std::vector<std::vector<uint8_t>> raw;
  };
  void work();
  void store(Job& job);
  void rethrow_failure();  // caller holds mutex_
  void recycle(size_t t, std::vector<uint8_t>&& buffer);

  std::vector<ChunkTarget> targets_;
  int64_t chunk_rows_;
  int64_t width_;
  bool growable_;
  std::string context_;
  int64_t extent_rows_ = 0;  // guarded by the HDF5 lock

  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable job_done_;
  std::deque<Job> queue_;
  std::vector<std::vector<std::vector<uint8_t>>> free_buffers_;  // per target
  size_t in_flight_ = 0;
  size_t max_in_flight_;
  bool stopping_ = false;
  std::exception_ptr failure_;
  std::vector<std::thread> threads_;
};

}  // namespace kpe
