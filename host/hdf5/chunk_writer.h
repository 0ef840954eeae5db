// Writes whole chunks of row-chunked datasets as jobs on the thread pool:
// each job runs the filter stages of one chunk (the slow part, which HDF5
// would run on a single thread) outside the HDF5 lock, then takes the lock
// only to store the finished bytes with H5Dwrite_chunk.
#pragma once

#include <hdf5.h>

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <vector>

#include "engine/base/thread_pool.h"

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
  // `pool` runs the jobs and must outlive the writer.
  ParallelChunkWriter(std::vector<ChunkTarget> targets, int64_t chunk_rows, int64_t width,
                      bool growable, ThreadPool& pool, std::string context);
  // Waits for the jobs running; chunks not yet started are dropped.
  ~ParallelChunkWriter();
  ParallelChunkWriter(const ParallelChunkWriter&) = delete;
  ParallelChunkWriter& operator=(const ParallelChunkWriter&) = delete;

  // A buffer of targets[t].chunk_bytes for the raw data of a chunk, reused
  // from a stored chunk when one is free (then its contents are stale):
  // fresh memory costs a zero fill and page faults per chunk.
  std::vector<uint8_t> take_buffer(size_t t);

  // Queues chunk `index` holding `rows` rows: raw[t] is the full-chunk raw
  // data for targets[t], rows past `rows` holding the fill value. Blocks
  // while too many chunks are in flight; rethrows the error of a finished
  // job. The caller must not hold the HDF5 lock and must not be a pool
  // task (it may wait for a job queued behind it). submit and finish are
  // called from one thread at a time.
  void submit(int64_t index, int64_t rows, std::vector<std::vector<uint8_t>> raw);
  // Waits until every submitted chunk is stored; rethrows a job's error.
  void finish();

 private:
  struct Job {
    int64_t index;
    int64_t rows;
    std::vector<std::vector<uint8_t>> raw;
  };
  void store(Job& job);
  void recycle(size_t t, std::vector<uint8_t>&& buffer);
  // Waits for the oldest chunk in flight; rethrows its error.
  void retire_oldest();

  std::vector<ChunkTarget> targets_;
  int64_t chunk_rows_;
  int64_t width_;
  bool growable_;
  ThreadPool& pool_;
  std::string context_;
  int64_t extent_rows_ = 0;  // guarded by the HDF5 lock
  size_t max_in_flight_;
  std::deque<std::future<void>> in_flight_;
  std::atomic<bool> stopping_{false};

  std::mutex buffers_mutex_;
  std::vector<std::vector<std::vector<uint8_t>>> free_buffers_;  // per target
};

}  // namespace kpe
