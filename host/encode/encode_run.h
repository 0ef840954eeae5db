// `kpe encode`: a weights file (/encoder) and a features file -> the mu and
// logvar of every sequence (see encode_output.h), a latents file that `kpe
// decode --latents` reads. Sequences go through the encoder in batches of
// `batch`; the output appears whole or not at all (AtomicOutput), and a bad
// weights or features file stops the run with one line naming the file and
// the item before the output exists (values that are not finite, which the
// rows show only as they are read, leave nothing behind either).
#pragma once

#include <cstdint>
#include <string>

namespace kpe {

struct EncodeRequest {
  std::string weights;
  std::string features;
  std::string output;
  std::string device = "auto";
  int64_t batch = 256;  // sequences per encoder call
  int threads = 0;      // 0: all cores
  bool force = false;
  bool quiet = false;
};

struct EncodeSummary {
  int64_t sequences = 0, frames = 0, batches = 0;
  std::string device;
  double encode_seconds = 0, total_seconds = 0;
};

EncodeSummary run_encode(const EncodeRequest& request);

}  // namespace kpe
