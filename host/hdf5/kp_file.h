// KP output files: the int8 Kinematic Phrases of every frame of a corpus
// (and optionally the float indicators), readable with stock h5py.
//
// Layout:
//   /kp          int8    [F30, P]   (P = 392 catalog columns)
//   /indicators  float32 [F30, P]   optional
//   /offsets     int64   [N + 1]    sequence n is rows offsets[n] .. offsets[n+1]-1
//   /names       UTF-8 strings [N]
//   /phrases     UTF-8 strings [P]  phrase identifier of each column
//   /available   uint8   [P]        1 where the source skeleton has every joint
//   root attributes: fps (30.0), threshold, profile, device, engine_version,
//   skeleton (of the source), source (input path)
// Both row datasets are chunked by kKpChunkFrames rows and use only filters
// built into HDF5 (scale-offset, deflate).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/base/thread_pool.h"

namespace kpe {

inline constexpr int64_t kKpChunkFrames = 4096;

// How /kp is stored. scaleoffset packs the -1/0/1 classes into 2 bits per
// value (a quarter of the size) and is fast; the gzip stages add zlib level
// 1 for a smaller file at a fraction of the speed. /indicators is always
// stored uncompressed: floats barely compress (zlib keeps ~85%) and zlib on
// them is far too slow to keep up with extraction.
enum class KpCompression { none, scaleoffset, scaleoffset_gzip, gzip };
std::string_view kp_compression_id(KpCompression c);  // "none", "scaleoffset", "scaleoffset+gzip", "gzip"
KpCompression kp_compression_from_id(std::string_view id);  // throws kpe::Error

struct KpFileHeader {
  std::vector<std::string> phrases;  // [P] column identifiers
  std::vector<uint8_t> available;    // [P]
  double threshold = 1e-4;
  std::string profile;
  std::string device;
  std::string engine_version;
  std::string skeleton;  // of the source corpus
  std::string source;    // input path
  bool with_indicators = false;
  KpCompression compression = KpCompression::scaleoffset;
  // Total rows when known before writing: datasets are created at that size
  // (no extension while writing) and commit() checks the count. -1: unknown.
  int64_t total_frames = -1;
};

// Streams a KP file. The file is written under a temporary name and appears
// at `path` only when commit() succeeds; a writer destroyed before that
// (an exception on the way) removes everything it wrote.
class KpWriter {
 public:
  // Checks the header and the output path (error if it exists and not
  // `force`), creates the temporary file and writes the header.
  // The chunks are encoded and stored as jobs on `pool`, which must outlive
  // the writer.
  KpWriter(const std::string& path, KpFileHeader header, bool force, ThreadPool& pool);
  ~KpWriter();
  KpWriter(const KpWriter&) = delete;
  KpWriter& operator=(const KpWriter&) = delete;

  // Appends `frames` rows: kp [frames, P] and, exactly when the header asks
  // for them, indicators [frames, P]. `batch_offsets` [n + 1] (0 ..
  // frames) and `names` [n] describe the sequences in these rows. A
  // sequence may come in pieces over consecutive appends (extraction splits
  // sequences longer than a batch): `last_continues` says that the last
  // sequence goes on in the next append, whose first sequence must then
  // have the same name. Batches may be of any size; the data is copied
  // before returning.
  void append(const int8_t* kp, const float* indicators, int64_t frames,
              std::span<const int64_t> batch_offsets, std::span<const std::string> names,
              bool last_continues = false);
  // Writes the remaining rows, /offsets and /names, closes the file and
  // moves it to `path`.
  void commit();


 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a KP file written by KpWriter (checked on open).
class KpReader {
 public:
  static KpReader open(const std::string& path);
  ~KpReader();
  KpReader(KpReader&&) noexcept;
  KpReader& operator=(KpReader&&) noexcept;

  const std::string& path() const;
  // with_indicators, compression (from the /kp filters) and total_frames
  // describe the file.
  const KpFileHeader& header() const;
  double fps() const;
  int64_t frames() const;
  int64_t sequences() const;
  int width() const;  // P
  const std::vector<int64_t>& offsets() const;
  const std::vector<std::string>& names() const;

  // Rows first .. first+count-1, [count, P] row-major.
  std::vector<int8_t> read_kp(int64_t first, int64_t count) const;
  std::vector<float> read_indicators(int64_t first, int64_t count) const;  // throws if absent
  // Memory the chunk caches take while rows are read: one row of chunks of
  // /kp and of /indicators, inflated (see batch_memory).
  int64_t chunk_cache_bytes() const;

 private:
  struct Impl;
  explicit KpReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace kpe
