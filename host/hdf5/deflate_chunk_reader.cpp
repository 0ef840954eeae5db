#include "host/hdf5/deflate_chunk_reader.h"

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <new>

#include "engine/base/error.h"
#include "host/hdf5/h5.h"

namespace kpe {

struct DeflateChunkReader::Chunk {
  int64_t index = 0;
  std::vector<uint8_t> stored;  // empty: never written (the fill value)
  bool filtered = true;         // false: stored as is (HDF5 skipped the filter)
  std::vector<float> frames;    // the chunk inflated ahead
};

std::unique_ptr<DeflateChunkReader> DeflateChunkReader::open(hid_t dataset, const std::string& context) {
  Hdf5Lock lock;
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED || H5Pget_nfilters(dcpl.get()) != 1) return nullptr;
  unsigned flags = 0, config = 0;
  size_t values = 0;
  if (H5Pget_filter2(dcpl.get(), 0, &flags, &values, nullptr, 0, nullptr, &config) != H5Z_FILTER_DEFLATE)
    return nullptr;
  const H5Handle type(H5Dget_type(dataset));
  if (H5Tequal(type.get(), H5T_NATIVE_FLOAT) <= 0) return nullptr;
  const std::vector<hsize_t> shape = dataset_shape(dataset);
  hsize_t chunk[3] = {0, 0, 0};
  if (shape.size() != 3 || H5Pget_chunk(dcpl.get(), 3, chunk) != 3 || chunk[0] == 0 || chunk[1] != shape[1] ||
      chunk[2] != shape[2])
    return nullptr;
  float fill = 0.0f;
  if (H5Pget_fill_value(dcpl.get(), H5T_NATIVE_FLOAT, &fill) < 0) return nullptr;
  const int64_t chunks = static_cast<int64_t>((shape[0] + chunk[0] - 1) / chunk[0]);
  return std::unique_ptr<DeflateChunkReader>(new DeflateChunkReader(dataset, context, static_cast<int64_t>(chunk[0]),
                                                                    static_cast<int64_t>(shape[1] * shape[2]),
                                                                    chunks, fill));
}

DeflateChunkReader::DeflateChunkReader(hid_t dataset, const std::string& context, int64_t chunk_frames,
                                       int64_t frame_floats, int64_t chunks, float fill)
    : dataset_(dataset),
      context_(context),
      chunk_frames_(chunk_frames),
      frame_floats_(frame_floats),
      chunks_(chunks),
      fill_(fill) {}

DeflateChunkReader::~DeflateChunkReader() {
  if (ahead_done_.valid()) ahead_done_.wait();
}

std::shared_ptr<DeflateChunkReader::Chunk> DeflateChunkReader::load(int64_t k) const {
  const size_t bytes = static_cast<size_t>(chunk_bytes());
  const int64_t start = k * chunk_frames_;
  const hsize_t offset[3] = {static_cast<hsize_t>(start), 0, 0};
  const std::string what = "cannot read dataset '/joints' chunk at frame " + std::to_string(start);
  auto chunk = std::make_shared<Chunk>();
  chunk->index = k;
  Hdf5Lock lock;
  unsigned mask = 0;
  haddr_t address = HADDR_UNDEF;
  hsize_t stored = 0;
  check_h5(H5Dget_chunk_info_by_coord(dataset_, offset, &mask, &address, &stored), context_, what,
           ErrorCategory::input);
  if (address == HADDR_UNDEF) return chunk;  // never written
  // Deflate never grows data beyond compressBound: a larger size is a
  // damaged index, refused before allocating it.
  if (stored > compressBound(static_cast<uLong>(bytes)))
    throw InputError(context_ + ": dataset '/joints' chunk at frame " + std::to_string(start) + ": stores " +
                     std::to_string(stored) + " bytes for " + std::to_string(bytes));
  chunk->stored.resize(static_cast<size_t>(stored));
  uint32_t read_mask = 0;
  check_h5(H5Dread_chunk(dataset_, H5P_DEFAULT, offset, &read_mask, chunk->stored.data()), context_, what,
           ErrorCategory::input);
  chunk->filtered = (read_mask & 1u) == 0;
  return chunk;
}

void DeflateChunkReader::inflate(Chunk& chunk, float* target) const {
  const size_t bytes = static_cast<size_t>(chunk_bytes());
  const std::string where = context_ + ": dataset '/joints' chunk at frame " + std::to_string(chunk.index * chunk_frames_);
  if (chunk.stored.empty()) {
    std::fill_n(target, bytes / sizeof(float), fill_);
  } else if (!chunk.filtered) {
    if (chunk.stored.size() != bytes)
      throw InputError(where + ": stores " + std::to_string(chunk.stored.size()) + " bytes unfiltered for " +
                       std::to_string(bytes));
    std::memcpy(target, chunk.stored.data(), bytes);
  } else {
    // A decompressor per thread: libdeflate's are not shared between calls
    // in flight, and allocating one per chunk costs more than small chunks.
    thread_local const std::unique_ptr<libdeflate_decompressor, decltype(&libdeflate_free_decompressor)>
        decompressor(libdeflate_alloc_decompressor(), &libdeflate_free_decompressor);
    if (!decompressor) throw std::bad_alloc();
    size_t size = 0;
    const libdeflate_result status = libdeflate_zlib_decompress(decompressor.get(), chunk.stored.data(),
                                                                chunk.stored.size(), target, bytes, &size);
    if (status != LIBDEFLATE_SUCCESS || size != bytes)
      throw InputError(where + ": does not inflate to its " + std::to_string(bytes) + " bytes (libdeflate status " +
                       std::to_string(static_cast<int>(status)) + ")");
  }
  chunk.stored = {};
}

void DeflateChunkReader::read(int64_t first, int64_t count, float* out, ThreadPool& pool) {
  if (count <= 0) return;
  const int64_t first_chunk = first / chunk_frames_, last_chunk = (first + count - 1) / chunk_frames_;
  const size_t bytes = static_cast<size_t>(chunk_bytes());
  // The frames of chunk k (inflated at `chunk`) that the read covers.
  auto copy_part = [&](int64_t k, const float* chunk) {
    const int64_t start = k * chunk_frames_;
    const int64_t from = std::max(first, start), to = std::min(first + count, start + chunk_frames_);
    std::memcpy(out + (from - first) * frame_floats_, chunk + (from - start) * frame_floats_,
                static_cast<size_t>((to - from) * frame_floats_) * sizeof(float));
  };
  int64_t next = first_chunk;
  if (first_chunk == kept_chunk_) copy_part(next++, kept_.data());

  // A chunk wholly inside the read inflates into `out`, one it covers only
  // in part into scratch: the last into kept_, for the next read.
  struct Job {
    std::shared_ptr<Chunk> chunk;
    float* target;
  };
  std::vector<Job> jobs;
  std::vector<float> first_part;
  for (int64_t k = next; k <= last_chunk; ++k) {
    const int64_t start = k * chunk_frames_;
    const bool whole = start >= first && start + chunk_frames_ <= first + count;
    if (ahead_ && ahead_->index == k) {
      const std::shared_ptr<Chunk> chunk = std::move(ahead_);
      ahead_.reset();
      ahead_done_.get();  // its error, if it has one
      if (whole) {
        std::memcpy(out + (start - first) * frame_floats_, chunk->frames.data(), bytes);
      } else if (k == last_chunk) {
        kept_.swap(chunk->frames);
        kept_chunk_ = k;
        copy_part(k, kept_.data());
      } else {
        copy_part(k, chunk->frames.data());
      }
      continue;
    }
    float* target = nullptr;
    if (whole) {
      target = out + (start - first) * frame_floats_;
    } else if (k == last_chunk) {
      kept_.resize(bytes / sizeof(float));
      kept_chunk_ = -1;  // until it is inflated
      target = kept_.data();
    } else {
      first_part.resize(bytes / sizeof(float));
      target = first_part.data();
    }
    jobs.push_back({load(k), target});
  }
  pool.parallel_for(static_cast<int64_t>(jobs.size()), 1, [&](int64_t begin, int64_t end) {
    for (int64_t j = begin; j < end; ++j) inflate(*jobs[j].chunk, jobs[j].target);
  });
  for (const Job& job : jobs) {
    if (job.target == first_part.data()) copy_part(job.chunk->index, first_part.data());
    if (job.target == kept_.data()) {
      kept_chunk_ = job.chunk->index;
      copy_part(job.chunk->index, kept_.data());
    }
  }

  // The next read starts in the chunk kept or the one after: inflate that
  // one ahead, on a worker, while this read's frames are used.
  const int64_t after = last_chunk + 1;
  if (after >= chunks_ || (ahead_ && ahead_->index == after)) return;
  if (ahead_done_.valid()) ahead_done_.wait();  // one this read did not use
  ahead_ = load(after);
  ahead_->frames.resize(bytes / sizeof(float));
  ahead_done_ = pool.submit([this, chunk = ahead_] { inflate(*chunk, chunk->frames.data()); });
}

}  // namespace kpe
