// The output file of `kpe encode` (written under an AtomicOutput's temporary
// name, batch after batch), a latents file that `kpe decode --latents`
// reads directly (host/decode/latents_file.h):
//   /mu       float32 [N, d_model]  the mean of each sequence's posterior
//   /logvar   float32 [N, d_model]  its log-variance (encoders that have one)
//   /z        the latents to decode: /mu itself (an HDF5 hard link, no copy)
//   /lengths  int64   [N]           each sequence's frames
//   /names    strings [N]
//   /y        int64   [N]           the features' /labels, when they had them
//   root attributes: device, architecture, input_kind, weights, features,
//   engine_version.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace kpe {

struct EncodeOutputInfo {
  std::string device, architecture, input_kind, weights, features;
};

class EncodeOutputFile {
 public:
  // Creates `path` with /mu (and /logvar) at their final size. Errors name
  // `output`, the file the user asked for (`path` is its temporary name).
  EncodeOutputFile(const std::string& path, const std::string& output, int64_t sequences, int d_model,
                   bool has_logvar);
  ~EncodeOutputFile();
  EncodeOutputFile(const EncodeOutputFile&) = delete;
  EncodeOutputFile& operator=(const EncodeOutputFile&) = delete;

  // Rows first .. first + count - 1 of /mu (and of /logvar when it has one).
  void write_rows(int64_t first, int64_t count, std::span<const float> mu, std::span<const float> logvar);
  // Writes /z, /lengths, /names, /y (when labels is not empty) and the
  // attributes, and closes the file.
  void finish(std::span<const int64_t> lengths, std::span<const std::string> names, std::span<const int64_t> labels,
              const EncodeOutputInfo& info);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kpe
