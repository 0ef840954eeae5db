// The output file of `kpe decode` (written under an AtomicOutput's temporary
// name, batch after batch):
//   /out      float32 [sum of lengths, output_dim]  every decoded frame
//   /kp       int8    [sum of lengths, output_dim]  KP decoders: classes {-1, 0, 1}
//   /offsets  int64   [N + 1]                        sequence n is rows offsets[n] .. offsets[n+1]-1
//   /names    strings [N]
//   root attributes: device, architecture ("actor" | "mld"), output, weights,
//   latents, engine_version, and threshold for KP decoders.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace kpe {

struct DecodeOutputInfo {
  std::string device, architecture, output_kind, weights, latents;
  double threshold = 0;  // written when has_kp
  bool has_kp = false;
};

class DecodeOutputFile {
 public:
  // Creates `path` with /out (and /kp) at their final size. Errors name
  // `output`, the file the user asked for (`path` is its temporary name).
  DecodeOutputFile(const std::string& path, const std::string& output, int64_t total_frames, int output_dim,
                   bool has_kp);
  ~DecodeOutputFile();
  DecodeOutputFile(const DecodeOutputFile&) = delete;
  DecodeOutputFile& operator=(const DecodeOutputFile&) = delete;

  // Rows first_row .. first_row + rows - 1 of /out (and /kp when classes is not empty).
  void write_rows(int64_t first_row, int64_t rows, std::span<const float> values, std::span<const int8_t> classes);
  // Writes /offsets, /names and the attributes and closes the file.
  void finish(std::span<const int64_t> offsets, std::span<const std::string> names, const DecodeOutputInfo& info);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kpe
