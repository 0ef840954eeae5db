#include "host/hdf5/deflate_chunk_reader.h"

#include <libdeflate.h>
#include <zlib.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <new>
#include <system_error>

#include "engine/base/error.h"
#include "host/hdf5/h5.h"

namespace kpe {

// Its buffers are reused from chunk to chunk (see spare_), so they only
// grow: `stored` holds `stored_size` bytes of its size.
struct DeflateChunkReader::Chunk {
  int64_t index = 0;
  HugePageBuffer stored;
  size_t stored_size = 0;  // 0: never written (the fill value)
  bool filtered = true;    // false: stored as is (HDF5 skipped the filter)
  HugePageBuffer frames;   // the chunk inflated ahead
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
  const H5Handle file(H5Iget_file_id(dataset));
  const H5Handle fapl(H5Fget_access_plist(file.get()));
  const H5Handle fcpl(H5Fget_create_plist(file.get()));
  void* handle = nullptr;
  hsize_t user_block = 0;
  if (H5Pget_driver(fapl.get()) != H5FD_SEC2 || H5Fget_vfd_handle(file.get(), fapl.get(), &handle) < 0 ||
      handle == nullptr || H5Pget_userblock(fcpl.get(), &user_block) < 0)
    return nullptr;
  // A duplicate, so that the reader's reads never depend on when HDF5
  // closes its own.
  const int fd = fcntl(*static_cast<int*>(handle), F_DUPFD_CLOEXEC, 0);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot duplicate the descriptor of " + context);
  const int64_t chunks = static_cast<int64_t>((shape[0] + chunk[0] - 1) / chunk[0]);
  return std::unique_ptr<DeflateChunkReader>(new DeflateChunkReader(dataset, context, fd, user_block,
                                                                    static_cast<int64_t>(chunk[0]),
                                                                    static_cast<int64_t>(shape[1] * shape[2]),
                                                                    chunks, fill));
}

DeflateChunkReader::DeflateChunkReader(hid_t dataset, const std::string& context, int fd, uint64_t base,
                                       int64_t chunk_frames, int64_t frame_floats, int64_t chunks, float fill)
    : dataset_(dataset),
      context_(context),
      fd_(fd),
      base_(base),
      chunk_frames_(chunk_frames),
      frame_floats_(frame_floats),
      chunks_(chunks),
      fill_(fill) {}

DeflateChunkReader::~DeflateChunkReader() {
  if (ahead_done_.valid()) ahead_done_.wait();
  close(fd_);
}

std::shared_ptr<DeflateChunkReader::Chunk> DeflateChunkReader::load(int64_t k) {
  const size_t bytes = static_cast<size_t>(chunk_bytes());
  const int64_t start = k * chunk_frames_;
  const hsize_t offset[3] = {static_cast<hsize_t>(start), 0, 0};
  const std::string what = "cannot read dataset '/joints' chunk at frame " + std::to_string(start);
  std::shared_ptr<Chunk> chunk;
  if (spare_.empty()) {
    chunk = std::make_shared<Chunk>();
  } else {
    chunk = std::move(spare_.back());
    spare_.pop_back();
  }
  chunk->index = k;
  chunk->stored_size = 0;
  unsigned mask = 0;
  haddr_t address = HADDR_UNDEF;
  hsize_t stored = 0;
  {
    Hdf5Lock lock;
    check_h5(H5Dget_chunk_info_by_coord(dataset_, offset, &mask, &address, &stored), context_, what,
             ErrorCategory::input);
  }
  if (address == HADDR_UNDEF) return chunk;  // never written
  const std::string where = context_ + ": dataset '/joints' chunk at frame " + std::to_string(start);
  // Deflate never grows data beyond compressBound: a larger size is a
  // damaged index, refused before allocating it.
  if (stored > compressBound(static_cast<uLong>(bytes)))
    throw InputError(where + ": stores " + std::to_string(stored) + " bytes for " + std::to_string(bytes));
  chunk->stored.reserve(static_cast<size_t>(stored));
  // A damaged index may point anywhere: past the end of the file is a
  // short read, refused; inside it, wrong bytes fail to inflate.
  for (size_t done = 0; done < stored;) {
    const ssize_t got = pread(fd_, chunk->stored.data() + done, static_cast<size_t>(stored) - done,
                              static_cast<off_t>(base_ + address + done));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(where + ": cannot read (" + std::strerror(errno) + ")");
    if (got == 0)
      throw InputError(where + ": its " + std::to_string(stored) + " bytes run past the end of the file");
    done += static_cast<size_t>(got);
  }
  chunk->stored_size = static_cast<size_t>(stored);
  chunk->filtered = (mask & 1u) == 0;
  return chunk;
}

void DeflateChunkReader::inflate(Chunk& chunk, float* target) const {
  const size_t bytes = static_cast<size_t>(chunk_bytes());
  const std::string where = context_ + ": dataset '/joints' chunk at frame " + std::to_string(chunk.index * chunk_frames_);
  if (chunk.stored_size == 0) {
    std::fill_n(target, bytes / sizeof(float), fill_);
  } else if (!chunk.filtered) {
    if (chunk.stored_size != bytes)
      throw InputError(where + ": stores " + std::to_string(chunk.stored_size) + " bytes unfiltered for " +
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
                                                                chunk.stored_size, target, bytes, &size);
    if (status != LIBDEFLATE_SUCCESS || size != bytes)
      throw InputError(where + ": does not inflate to its " + std::to_string(bytes) + " bytes (libdeflate status " +
                       std::to_string(static_cast<int>(status)) + ")");
  }
}

void DeflateChunkReader::recycle(const std::shared_ptr<Chunk>& chunk) { spare_.push_back(chunk); }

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
  if (first_chunk == kept_chunk_) copy_part(next++, kept_.floats());

  // A chunk wholly inside the read inflates into `out`, one it covers only
  // in part into scratch: the last into kept_, for the next read.
  struct Job {
    std::shared_ptr<Chunk> chunk;
    float* target;
  };
  std::vector<Job> jobs;
  HugePageBuffer first_part;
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
        std::swap(kept_, chunk->frames);
        kept_chunk_ = k;
        copy_part(k, kept_.floats());
      } else {
        copy_part(k, chunk->frames.floats());
      }
      recycle(chunk);
      continue;
    }
    float* target = nullptr;
    if (whole) {
      target = out + (start - first) * frame_floats_;
    } else if (k == last_chunk) {
      kept_.reserve(bytes);
      kept_chunk_ = -1;  // until it is inflated
      target = kept_.floats();
    } else {
      first_part.reserve(bytes);
      target = first_part.floats();
    }
    jobs.push_back({load(k), target});
  }
  pool.parallel_for(static_cast<int64_t>(jobs.size()), 1, [&](int64_t begin, int64_t end) {
    for (int64_t j = begin; j < end; ++j) inflate(*jobs[j].chunk, jobs[j].target);
  });
  for (const Job& job : jobs) {
    if (job.target == first_part.floats()) copy_part(job.chunk->index, first_part.floats());
    if (job.target == kept_.floats()) {
      kept_chunk_ = job.chunk->index;
      copy_part(job.chunk->index, kept_.floats());
    }
    recycle(job.chunk);
  }

  // The next read starts in the chunk kept or the one after: inflate that
  // one ahead, on a worker, while this read's frames are used.
  const int64_t after = last_chunk + 1;
  if (after >= chunks_ || (ahead_ && ahead_->index == after)) return;
  if (ahead_done_.valid()) {  // one this read did not use
    ahead_done_.wait();
    recycle(ahead_);
  }
  ahead_ = load(after);
  ahead_->frames.reserve(bytes);
  ahead_done_ = pool.submit([this, chunk = ahead_] { inflate(*chunk, chunk->frames.floats()); });
}

}  // namespace kpe
