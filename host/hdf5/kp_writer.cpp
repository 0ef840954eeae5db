// KpWriter (kp_file.h): the header, the row datasets and their chunks,
// encoded on the pool and stored with H5Dwrite_chunk, committed atomically.
#include <algorithm>
#include <cstring>
#include <functional>
#include <utility>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/motion/motion.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/chunk_filters.h"
#include "host/hdf5/chunk_writer.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/kp_checks.h"
#include "host/hdf5/kp_file.h"
#include "host/hdf5/scaleoffset_int8.h"
#include "host/hdf5/sequence_offsets.h"

namespace kpe {
namespace {
// zlib level 1: on extracted KP, levels 2 to 4 take up to 1.7 times as long
// for 5 to 15% fewer bytes.
constexpr int kGzipLevel = 1;
constexpr int8_t kKpFill = 0;
constexpr float kIndicatorFill = 0.0f;
bool uses_gzip(KpCompression c) {
  return c == KpCompression::gzip || c == KpCompression::scaleoffset_gzip;
}
bool uses_scaleoffset(KpCompression c) {
  return c == KpCompression::scaleoffset || c == KpCompression::scaleoffset_gzip;
}



void check_header(const std::string& path, const KpFileHeader& h) {
  if (h.phrases.empty()) throw Error(path + ": KP header has no phrases");
  if (h.available.size() != h.phrases.size())
    throw Error(path + ": KP header has " + std::to_string(h.available.size()) +
                " availability flags for " + std::to_string(h.phrases.size()) + " phrases");
  if (h.total_frames < -1) throw Error(path + ": KP header total_frames is negative");
}

// The dataset's filter pipeline in HDF5 terms; kp_chunk_encoder() runs the
// same stages by hand.
void add_kp_filters(hid_t dcpl, KpCompression c) {
  if (uses_scaleoffset(c)) H5Pset_scaleoffset(dcpl, H5Z_SO_INT, H5Z_SO_INT_MINBITS_DEFAULT);
  if (uses_gzip(c)) H5Pset_deflate(dcpl, kGzipLevel);
}

// /indicators is stored as it is: shuffle + zlib level 1 keeps about 85% of
// the bytes of extracted indicators at some 30,000 frames per second and
// thread, far slower than extraction.
std::vector<uint8_t> unfiltered_chunk(std::vector<uint8_t>& raw) { return std::move(raw); }

ChunkEncoder kp_chunk_encoder(KpCompression c) {
  return [c](std::vector<uint8_t>& raw) {
    if (c == KpCompression::none) return unfiltered_chunk(raw);
    if (c == KpCompression::gzip) return zlib_compress(raw, kGzipLevel);
    std::vector<uint8_t> packed =
        encode_scaleoffset_int8({reinterpret_cast<const int8_t*>(raw.data()), raw.size()}, kKpFill);
    return uses_gzip(c) ? zlib_compress(packed, kGzipLevel) : packed;
  };
}

struct RowDatasetSpec {
  const char* name;
  hid_t file_type;
  hid_t fill_type;
  const void* fill;
  std::function<void(hid_t dcpl)> add_filters;
};

// A [rows, width] dataset chunked by whole-width row blocks; the row count
// may grow (unlimited maximum) so that streams of unknown length fit.
H5Handle create_row_dataset(hid_t file, const RowDatasetSpec& spec, int64_t rows,
                            int64_t chunk_rows, int64_t width, const std::string& context) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(width)};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, static_cast<hsize_t>(width)};
  const hsize_t chunk[2] = {static_cast<hsize_t>(chunk_rows), static_cast<hsize_t>(width)};
  const H5Handle space(H5Screate_simple(2, dims, max_dims));
  const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), 2, chunk);
  // The encoders pad edge chunks with this value, and the scale-offset
  // encoding depends on it: it must be set, not left to the default.
  H5Pset_fill_value(dcpl.get(), spec.fill_type, spec.fill);
  spec.add_filters(dcpl.get());
  return checked_h5(H5Dcreate2(file, spec.name, spec.file_type, space.get(), H5P_DEFAULT,
                               dcpl.get(), H5P_DEFAULT),
                    context, std::string("cannot create dataset '/") + spec.name + "'");
}

void write_header(hid_t file, const KpFileHeader& h, const std::string& context) {
  write_string_dataset(file, "phrases", h.phrases, context);
  write_vector_dataset(file, "available", H5T_STD_U8LE, H5T_NATIVE_UINT8, h.available.data(),
                       h.available.size(), context);
  write_double_attribute(file, "fps", kKpFps, context);
  write_double_attribute(file, "threshold", h.threshold, context);
  write_string_attribute(file, "profile", h.profile, context);
  write_string_attribute(file, "device", h.device, context);
  write_string_attribute(file, "engine_version", h.engine_version, context);
  write_string_attribute(file, "skeleton", h.skeleton, context);
  write_string_attribute(file, "source", h.source, context);
}

void check_batch(const std::string& context, bool want_indicators, const float* indicators,
                 int64_t frames, std::span<const int64_t> offsets,
                 std::span<const std::string> names) {
  if (want_indicators != (indicators != nullptr))
    throw Error(context + ": append: indicators " +
                (want_indicators ? "missing (the header asks for them)"
                                 : "given but the header does not ask for them"));
  if (offsets.size() != names.size() + 1)
    throw Error(context + ": append: " + std::to_string(names.size()) + " names for " +
                std::to_string(offsets.size()) + " batch offsets (needs one offset more)");
  if (offsets.front() != 0 || offsets.back() != frames)
    throw Error(context + ": append: batch offsets must run from 0 to the batch's " +
                std::to_string(frames) + " frames");
  for (size_t n = 0; n < names.size(); ++n)
    if (offsets[n + 1] < offsets[n])
      throw Error(context + ": append: sequence " + shown_text(names[n]) + ": batch offsets decrease");
}

}  // namespace


struct KpWriter::Impl {
  Impl(const std::string& path, KpFileHeader h, bool force)
      : output(path, force), context(path), header(std::move(h)),
        width(static_cast<int64_t>(header.phrases.size())) {}

  void create_file(ThreadPool& pool);
  void take_rows(const int8_t* kp, const float* indicators, int64_t rows);
  void take_buffers();
  void submit_pending();
  void close_file();

  // Declared first so that it is destroyed last, after the file is closed:
  // it then removes the temporary file unless committed.
  AtomicOutput output;
  std::string context;
  KpFileHeader header;
  int64_t width;
  int64_t chunk_rows = kKpChunkFrames;
  H5Handle file, kp, indicators;
  std::vector<int64_t> offsets{0};
  std::vector<std::string> names;
  std::vector<uint8_t> kp_pending, indicators_pending;  // one raw chunk each
  int64_t pending_rows = 0;
  int64_t next_chunk = 0;
  int64_t frames = 0;
  bool open_sequence = false;  // the last sequence goes on in the next append
  bool committed = false;
  // Declared last: its jobs finish before the datasets close.
  std::unique_ptr<ParallelChunkWriter> chunks;
};

void KpWriter::Impl::create_file(ThreadPool& pool) {
  const bool sized = header.total_frames >= 0;
  // A file known to be short gets one short chunk instead of a 4,096-row
  // chunk of padding.
  if (sized && header.total_frames > 0) chunk_rows = std::min(kKpChunkFrames, header.total_frames);
  const int64_t initial_rows = sized ? header.total_frames : 0;
  std::vector<ChunkTarget> targets;
  {
    Hdf5Lock lock;
    file = create_hdf5_file(output.temp_path(), context);
    write_header(file.get(), header, context);
    const RowDatasetSpec kp_spec{"kp", H5T_STD_I8LE, H5T_NATIVE_INT8, &kKpFill,
                                 [&](hid_t dcpl) { add_kp_filters(dcpl, header.compression); }};
    kp = create_row_dataset(file.get(), kp_spec, initial_rows, chunk_rows, width, context);
    targets.push_back({kp.get(), static_cast<size_t>(chunk_rows * width),
                       kp_chunk_encoder(header.compression)});
    if (header.with_indicators) {
      const RowDatasetSpec spec{"indicators", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, &kIndicatorFill,
                                [](hid_t) {}};
      indicators = create_row_dataset(file.get(), spec, initial_rows, chunk_rows, width, context);
      targets.push_back({indicators.get(), chunk_rows * width * sizeof(float),
                         unfiltered_chunk});
    }
  }
  chunks = std::make_unique<ParallelChunkWriter>(std::move(targets), chunk_rows, width, !sized,
                                                 pool, context);
  take_buffers();
}

void KpWriter::Impl::take_buffers() {
  kp_pending = chunks->take_buffer(0);
  if (header.with_indicators) indicators_pending = chunks->take_buffer(1);
}

void KpWriter::Impl::take_rows(const int8_t* kp_rows, const float* indicator_rows, int64_t rows) {
  while (rows > 0) {
    const int64_t take = std::min(rows, chunk_rows - pending_rows);
    std::memcpy(kp_pending.data() + pending_rows * width, kp_rows, take * width);
    kp_rows += take * width;
    if (indicator_rows) {
      std::memcpy(indicators_pending.data() + pending_rows * width * sizeof(float), indicator_rows,
                  take * width * sizeof(float));
      indicator_rows += take * width;
    }
    pending_rows += take;
    rows -= take;
    if (pending_rows == chunk_rows) submit_pending();
  }
}

// Hands the pending chunk to the encoders and takes buffers for the next.
// The rows past the end of a last, partial chunk get the fill value 0.
void KpWriter::Impl::submit_pending() {
  const int64_t unused_rows = chunk_rows - pending_rows;
  std::memset(kp_pending.data() + pending_rows * width, 0, unused_rows * width);
  std::vector<std::vector<uint8_t>> raw;
  raw.push_back(std::move(kp_pending));
  if (header.with_indicators) {
    std::memset(indicators_pending.data() + pending_rows * width * sizeof(float), 0,
                unused_rows * width * sizeof(float));
    raw.push_back(std::move(indicators_pending));
  }
  chunks->submit(next_chunk++, pending_rows, std::move(raw));
  pending_rows = 0;
  take_buffers();
}

void KpWriter::Impl::close_file() {
  Hdf5Lock lock;
  write_vector_dataset(file.get(), "offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, offsets.data(),
                       offsets.size(), context);
  write_string_dataset(file.get(), "names", names, context);
  kp.reset();
  indicators.reset();
  check_h5(H5Fclose(file.release()), context, "cannot finish writing the file");
}

KpWriter::KpWriter(const std::string& path, KpFileHeader header, bool force, ThreadPool& pool) {
  check_header(path, header);
  impl_ = std::make_unique<Impl>(path, std::move(header), force);
  impl_->create_file(pool);
}

KpWriter::~KpWriter() = default;


void KpWriter::append(const int8_t* kp, const float* indicators, int64_t frames,
                      std::span<const int64_t> batch_offsets, std::span<const std::string> names,
                      bool last_continues) {
  Impl& w = *impl_;
  if (w.committed) throw Error(w.context + ": append after commit");
  check_batch(w.context, w.header.with_indicators, indicators, frames, batch_offsets, names);
  if (w.header.total_frames >= 0 && w.frames + frames > w.header.total_frames)
    throw Error(w.context + ": append: more frames than the " +
                std::to_string(w.header.total_frames) + " announced");
  size_t n = 1;
  if (w.open_sequence) {  // the first rows continue the sequence left open
    if (names.empty() || names.front() != w.names.back())
      throw Error(w.context + ": append: sequence " + shown_text(w.names.back()) + " was left open but this batch " +
                  (names.empty() ? "is empty" : "starts with sequence " + shown_text(names.front())));
    w.offsets.back() = w.frames + batch_offsets[n++];
  }
  for (; n < batch_offsets.size(); ++n) w.offsets.push_back(w.frames + batch_offsets[n]);
  w.names.insert(w.names.end(), names.begin() + (w.open_sequence ? 1 : 0), names.end());
  w.open_sequence = last_continues && !names.empty();
  w.take_rows(kp, indicators, frames);
  w.frames += frames;
}

void KpWriter::commit() {
  Impl& w = *impl_;
  if (w.committed) throw Error(w.context + ": commit called twice");
  if (w.open_sequence) throw Error(w.context + ": commit: sequence " + shown_text(w.names.back()) + " was left open");
  if (w.pending_rows > 0) w.submit_pending();
  w.chunks->finish();
  w.chunks.reset();
  if (w.header.total_frames >= 0 && w.frames != w.header.total_frames)
    throw Error(w.context + ": wrote " + std::to_string(w.frames) + " frames but " +
                std::to_string(w.header.total_frames) + " were announced");
  w.close_file();
  w.output.commit();
  w.committed = true;
}

}  // namespace kpe
