// `kpe decode`: a weights file and a latents file -> the decoded frames of
// every latent (see decode_output.h), or, with to_corpus, a motion corpus of
// the joints a HumanML3D-feature decoder's output encodes. Latents go through
// the decoder in batches of `batch` sequences; the output appears whole or
// not at all (AtomicOutput), and bad input stops the run with one line
// naming the file and the item before anything is written.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace kpe {

struct DecodeRequest {
  std::string weights;
  std::string latents;
  std::string output;
  std::string device = "auto";
  int64_t batch = 256;              // sequences per decoder call
  std::optional<double> threshold;  // KP decoders; default 1e-4, the engine's
  bool to_corpus = false;           // humanml3d decoders: write joints as a corpus
  std::string mean_path, std_path;  // .npy [263]: undo HumanML3D's normalisation (to_corpus)
  int threads = 0;                  // 0: all cores
  bool force = false;
  bool quiet = false;
};

struct DecodeSummary {
  int64_t sequences = 0, frames = 0, batches = 0;
  std::string device;
  double decode_seconds = 0, total_seconds = 0;
};

DecodeSummary run_decode(const DecodeRequest& request);

}  // namespace kpe
