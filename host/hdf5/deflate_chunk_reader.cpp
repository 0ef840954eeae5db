#include "host/hdf5/deflate_chunk_reader.h"

#include <libdeflate.h>
#include <zlib.h>

#include <fcntl.h>
#include <sys/stat.h>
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

// The stored chunks of one row. Its buffers are reused from row to row
// (see spare_), so they only grow.
struct DeflateChunkReader::Row {
  struct Chunk {
    size_t offset = 0, size = 0;  // in `stored`; size 0: never written (the fill value)
    unsigned skipped = 0;         // HDF5's filter mask: the filters it skipped for this chunk
  };
  int64_t index = 0;
  std::vector<Chunk> chunks;  // joint blocks major, coordinate blocks minor
  HugePageBuffer stored;      // their bytes, one after another
  HugePageBuffer frames;      // the row inflated ahead
};

// One chunk to inflate, into the frames of its row.
struct DeflateChunkReader::Job {
  const Row* row;
  size_t chunk;
  float* target;
};

std::unique_ptr<DeflateChunkReader> DeflateChunkReader::open(hid_t dataset, const std::string& context) {
  Hdf5Lock lock;
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  const int filters = H5Pget_nfilters(dcpl.get());
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED || filters < 1 || filters > 2) return nullptr;
  unsigned flags = 0, config = 0;
  size_t values = 1;
  unsigned element_size = 0;
  if (filters == 2 && (H5Pget_filter2(dcpl.get(), 0, &flags, &values, &element_size, 0, nullptr, &config) !=
                           H5Z_FILTER_SHUFFLE ||
                       element_size != sizeof(float)))
    return nullptr;
  values = 0;
  if (H5Pget_filter2(dcpl.get(), filters - 1, &flags, &values, nullptr, 0, nullptr, &config) != H5Z_FILTER_DEFLATE)
    return nullptr;
  const H5Handle type(H5Dget_type(dataset));
  if (H5Tequal(type.get(), H5T_NATIVE_FLOAT) <= 0) return nullptr;
  const std::vector<hsize_t> shape = dataset_shape(dataset);
  hsize_t chunk[3] = {0, 0, 0};
  if (shape.size() != 3 || H5Pget_chunk(dcpl.get(), 3, chunk) != 3 || chunk[0] == 0 || chunk[1] == 0 ||
      chunk[2] == 0)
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
  struct stat status;
  if (fstat(fd, &status) != 0) {
    close(fd);
    throw InputError(context + ": cannot read (" + std::strerror(errno) + ")");
  }
  const int64_t dims[3] = {static_cast<int64_t>(shape[0]), static_cast<int64_t>(shape[1]),
                           static_cast<int64_t>(shape[2])};
  const int64_t chunk_dims[3] = {static_cast<int64_t>(chunk[0]), static_cast<int64_t>(chunk[1]),
                                 static_cast<int64_t>(chunk[2])};
  return std::unique_ptr<DeflateChunkReader>(
      new DeflateChunkReader(dataset, context, fd, static_cast<uint64_t>(status.st_size), user_block, dims,
                             chunk_dims, filters == 2, fill));
}

DeflateChunkReader::DeflateChunkReader(hid_t dataset, const std::string& context, int fd, uint64_t file_size,
                                       uint64_t base, const int64_t shape[3], const int64_t chunk[3], bool shuffled,
                                       float fill)
    : dataset_(dataset),
      context_(context),
      fd_(fd),
      file_size_(file_size),
      base_(base),
      shape_{shape[0], shape[1], shape[2]},
      chunk_{chunk[0], chunk[1], chunk[2]},
      frame_floats_(shape[1] * shape[2]),
      chunks_per_row_(((shape[1] + chunk[1] - 1) / chunk[1]) * ((shape[2] + chunk[2] - 1) / chunk[2])),
      rows_((shape[0] + chunk[0] - 1) / chunk[0]),
      shuffled_(shuffled),
      fill_(fill) {}

DeflateChunkReader::~DeflateChunkReader() {
  if (ahead_done_.valid()) ahead_done_.wait();
  close(fd_);
}

std::shared_ptr<DeflateChunkReader::Row> DeflateChunkReader::load(int64_t r) {
  const size_t raw = static_cast<size_t>(chunk_[0] * chunk_[1] * chunk_[2]) * sizeof(float);
  const int64_t start = r * chunk_[0];
  const std::string where = context_ + ": dataset '/joints' chunk at frame " + std::to_string(start);
  std::shared_ptr<Row> row;
  if (spare_.empty()) {
    row = std::make_shared<Row>();
  } else {
    row = std::move(spare_.back());
    spare_.pop_back();
  }
  row->index = r;
  row->chunks.assign(static_cast<size_t>(chunks_per_row_), {});
  std::vector<haddr_t> addresses(row->chunks.size(), HADDR_UNDEF);
  size_t total = 0;
  {
    Hdf5Lock lock;
    size_t c = 0;
    for (int64_t j = 0; j < shape_[1]; j += chunk_[1]) {
      for (int64_t k = 0; k < shape_[2]; k += chunk_[2], ++c) {
        const hsize_t offset[3] = {static_cast<hsize_t>(start), static_cast<hsize_t>(j), static_cast<hsize_t>(k)};
        hsize_t stored = 0;
        check_h5(H5Dget_chunk_info_by_coord(dataset_, offset, &row->chunks[c].skipped, &addresses[c], &stored),
                 context_, "cannot read dataset '/joints' chunk at frame " + std::to_string(start),
                 ErrorCategory::input);
        if (addresses[c] == HADDR_UNDEF) continue;  // never written
        // Deflate never grows data beyond compressBound: a larger size is
        // a damaged index, refused before allocating it.
        if (stored == 0 || stored > compressBound(static_cast<uLong>(raw)))
          throw InputError(where + ": stores " + std::to_string(stored) + " bytes for " + std::to_string(raw));
        if (base_ + addresses[c] > file_size_ || stored > file_size_ - base_ - addresses[c])
          throw InputError(where + ": its " + std::to_string(stored) + " bytes run past the end of the file");
        row->chunks[c].offset = total;
        row->chunks[c].size = static_cast<size_t>(stored);
        total += row->chunks[c].size;
      }
    }
  }
  row->stored.reserve(total);
  // A damaged index may point anywhere: past the end of the file is a
  // short read, refused; inside it, wrong bytes fail to inflate.
  for (size_t c = 0; c < row->chunks.size(); ++c) {
    const Row::Chunk& chunk = row->chunks[c];
    for (size_t done = 0; done < chunk.size;) {
      const ssize_t got = pread(fd_, row->stored.data() + chunk.offset + done, chunk.size - done,
                                static_cast<off_t>(base_ + addresses[c] + done));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) throw InputError(where + ": cannot read (" + std::strerror(errno) + ")");
      if (got == 0)
        throw InputError(where + ": its " + std::to_string(chunk.size) + " bytes run past the end of the file");
      done += static_cast<size_t>(got);
    }
  }
  return row;
}

namespace {

// Inflates the first out_size bytes of the zlib stream `in` into `out`,
// leaving the rest of the stream unread; false when it is damaged or
// shorter. zlib, not libdeflate: libdeflate inflates whole streams only.
bool inflate_prefix(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size) {
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) throw std::bad_alloc();
  stream.next_in = const_cast<uint8_t*>(in);
  stream.next_out = out;
  // zlib counts in 32 bits: it is given at most 1 GiB of input and of
  // output at a time.
  constexpr size_t kStep = size_t{1} << 30;
  size_t in_left = in_size, out_left = out_size;
  bool filled = false;
  for (;;) {
    if (stream.avail_in == 0) {
      stream.avail_in = static_cast<uInt>(std::min(in_left, kStep));
      in_left -= stream.avail_in;
    }
    if (stream.avail_out == 0) {
      if (out_left == 0) {
        filled = true;
        break;
      }
      stream.avail_out = static_cast<uInt>(std::min(out_left, kStep));
      out_left -= stream.avail_out;
    }
    const int status = inflate(&stream, Z_NO_FLUSH);
    if (status == Z_STREAM_END) {
      filled = stream.avail_out == 0 && out_left == 0;
      break;
    }
    // No progress with all the input given: the stream stops short.
    const bool input_left = stream.avail_in > 0 || in_left > 0;
    if (status != Z_OK && !(status == Z_BUF_ERROR && input_left)) break;
  }
  inflateEnd(&stream);
  return filled;
}

}  // namespace

void DeflateChunkReader::inflate(const Row& row, size_t c, float* target) const {
  const Row::Chunk& chunk = row.chunks[c];
  const size_t floats = static_cast<size_t>(chunk_[0] * chunk_[1] * chunk_[2]), raw = floats * sizeof(float);
  const int64_t coord_blocks = (shape_[2] + chunk_[2] - 1) / chunk_[2];
  const int64_t j0 = static_cast<int64_t>(c) / coord_blocks * chunk_[1], k0 = static_cast<int64_t>(c) % coord_blocks * chunk_[2];
  const int64_t joints = std::min(chunk_[1], shape_[1] - j0), coords = std::min(chunk_[2], shape_[2] - k0);
  // The frames of the chunk inside the dataset: all but in the last row.
  const int64_t frames = row_frames(row.index);
  const auto where = [&] {
    return context_ + ": dataset '/joints' chunk at frame " + std::to_string(row.index * chunk_[0]) +
           (chunks_per_row_ > 1 ? ", joint " + std::to_string(j0) + ", coordinate " + std::to_string(k0) : "");
  };
  // The part of the row's frames [frames, J, 3] this chunk [C, Jc, Kc] covers.
  const auto each_value = [&](auto&& set) {
    for (int64_t f = 0; f < frames; ++f)
      for (int64_t j = 0; j < joints; ++j)
        for (int64_t k = 0; k < coords; ++k)
          set(target + (f * shape_[1] + j0 + j) * shape_[2] + k0 + k, static_cast<size_t>((f * chunk_[1] + j) * chunk_[2] + k));
  };
  if (chunk.size == 0) {
    each_value([&](float* to, size_t) { *to = fill_; });
    return;
  }
  const unsigned deflate_bit = shuffled_ ? 2u : 1u;
  const bool deflated = (chunk.skipped & deflate_bit) == 0, shuffled = shuffled_ && (chunk.skipped & 1u) == 0;
  // A chunk laid out as the row's frames (whole frames, not shuffled)
  // inflates straight into them; any other through a scratch buffer.
  const bool direct = chunk_[1] == shape_[1] && chunk_[2] == shape_[2] && !shuffled;
  const uint8_t* bytes = row.stored.data() + chunk.offset;
  thread_local HugePageBuffer scratch;
  if (deflated && frames < chunk_[0] && !shuffled) {
    // A chunk that passes the end of the dataset (chunks of an extendible
    // dataset can be far larger than its frames) holds the frames inside
    // first: only those are inflated, so a small file declaring huge
    // chunks costs what its frames do.
    const size_t prefix = static_cast<size_t>(frames * chunk_[1] * chunk_[2]) * sizeof(float);
    uint8_t* into = reinterpret_cast<uint8_t*>(target);
    if (!direct) {
      scratch.reserve(prefix);
      into = scratch.data();
    }
    if (!inflate_prefix(bytes, chunk.size, into, prefix))
      throw InputError(where() + ": does not inflate to the " + std::to_string(prefix) + " bytes of its " +
                       std::to_string(frames) + " frames");
    if (direct) return;
    bytes = scratch.data();
  } else if (deflated) {
    // A decompressor per thread: libdeflate's are not shared between calls
    // in flight, and allocating one per chunk costs more than small chunks.
    thread_local const std::unique_ptr<libdeflate_decompressor, decltype(&libdeflate_free_decompressor)>
        decompressor(libdeflate_alloc_decompressor(), &libdeflate_free_decompressor);
    if (!decompressor) throw std::bad_alloc();
    uint8_t* into = reinterpret_cast<uint8_t*>(target);
    if (!direct) {
      scratch.reserve(raw);
      into = scratch.data();
    }
    size_t size = 0;
    const libdeflate_result status =
        libdeflate_zlib_decompress(decompressor.get(), bytes, chunk.size, into, raw, &size);
    if (status != LIBDEFLATE_SUCCESS || size != raw)
      throw InputError(where() + ": does not inflate to its " + std::to_string(raw) + " bytes (libdeflate status " +
                       std::to_string(static_cast<int>(status)) + ")");
    if (direct) return;
    bytes = scratch.data();
  } else if (chunk.size != raw) {
    throw InputError(where() + ": stores " + std::to_string(chunk.size) + " bytes unfiltered for " +
                     std::to_string(raw));
  }
  if (shuffled) {
    // HDF5's shuffle stores byte b of every value in the b-th quarter.
    each_value([&](float* to, size_t i) {
      const uint8_t value[4] = {bytes[i], bytes[floats + i], bytes[2 * floats + i], bytes[3 * floats + i]};
      std::memcpy(to, value, sizeof value);
    });
  } else {
    each_value([&](float* to, size_t i) { std::memcpy(to, bytes + i * sizeof(float), sizeof(float)); });
  }
}

void DeflateChunkReader::inflate_all(const std::vector<Job>& jobs, ThreadPool& pool) const {
  pool.parallel_for(static_cast<int64_t>(jobs.size()), 1, [&](int64_t begin, int64_t end) {
    for (int64_t j = begin; j < end; ++j) inflate(*jobs[j].row, jobs[j].chunk, jobs[j].target);
  });
}

void DeflateChunkReader::recycle(const std::shared_ptr<Row>& row) { spare_.push_back(row); }

void DeflateChunkReader::read(int64_t first, int64_t count, float* out, ThreadPool& pool) {
  if (count <= 0) return;
  const int64_t rows = chunk_[0];  // frames per row
  const int64_t first_row = first / rows, last_row = (first + count - 1) / rows;
  const size_t bytes = static_cast<size_t>(row_bytes());
  const auto bytes_of = [&](int64_t r) { return static_cast<size_t>(row_frames(r) * frame_floats_) * sizeof(float); };
  // The frames of row r (inflated at `frames`) that the read covers.
  auto copy_part = [&](int64_t r, const float* frames) {
    const int64_t start = r * rows;
    const int64_t from = std::max(first, start), to = std::min(first + count, start + rows);
    std::memcpy(out + (from - first) * frame_floats_, frames + (from - start) * frame_floats_,
                static_cast<size_t>((to - from) * frame_floats_) * sizeof(float));
  };
  int64_t next = first_row;
  if (first_row == kept_row_) copy_part(next++, kept_.floats());

  // A row wholly inside the read inflates into `out`, one it covers only in
  // part into scratch: the last into kept_, for the next read.
  std::vector<std::shared_ptr<Row>> loaded;
  std::vector<Job> jobs;
  for (int64_t r = next; r <= last_row; ++r) {
    const int64_t start = r * rows;
    const bool whole = start >= first && start + rows <= first + count;
    if (ahead_ && ahead_->index == r) {
      const std::shared_ptr<Row> row = std::move(ahead_);
      ahead_.reset();
      ahead_done_.get();  // its error, if it has one
      if (whole) {
        std::memcpy(out + (start - first) * frame_floats_, row->frames.data(), bytes);
      } else if (r == last_row) {
        std::swap(kept_, row->frames);
        kept_row_ = r;
        copy_part(r, kept_.floats());
      } else {
        copy_part(r, row->frames.floats());
      }
      recycle(row);
      continue;
    }
    float* target = nullptr;
    if (whole) {
      target = out + (start - first) * frame_floats_;
    } else if (r == last_row) {
      kept_.reserve(bytes_of(r));
      kept_row_ = -1;  // until it is inflated
      target = kept_.floats();
    } else {
      first_part_.reserve(bytes_of(r));
      target = first_part_.floats();
    }
    loaded.push_back(load(r));
    for (size_t c = 0; c < loaded.back()->chunks.size(); ++c) jobs.push_back({loaded.back().get(), c, target});
  }
  inflate_all(jobs, pool);
  for (const std::shared_ptr<Row>& row : loaded) {
    const int64_t start = row->index * rows;
    const bool whole = start >= first && start + rows <= first + count;
    if (!whole && row->index == last_row) {
      kept_row_ = row->index;
      copy_part(row->index, kept_.floats());
    } else if (!whole) {
      copy_part(row->index, first_part_.floats());
    }
    recycle(row);
  }

  // The next read starts in the row kept or the one after: inflate that
  // one ahead, on the pool, while this read's frames are used.
  const int64_t after = last_row + 1;
  if (after >= rows_ || (ahead_ && ahead_->index == after)) return;
  if (ahead_done_.valid()) {  // one this read did not use
    ahead_done_.wait();
    recycle(ahead_);
  }
  ahead_ = load(after);
  ahead_->frames.reserve(bytes_of(after));
  ahead_done_ = pool.submit([this, row = ahead_, &pool] {
    std::vector<Job> row_jobs;
    for (size_t c = 0; c < row->chunks.size(); ++c) row_jobs.push_back({row.get(), c, row->frames.floats()});
    inflate_all(row_jobs, pool);
  });
}

}  // namespace kpe
