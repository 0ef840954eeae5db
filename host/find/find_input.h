// The input of `kpe find`, a KP file or a motion corpus, read piece by
// piece within a memory budget (as describe reads it: plan_split_batches
// over the sequences), each piece with its classes, its indicators when the
// input has them and its sequence's standing height.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"

namespace kpe {

struct SequencePiece;  // batch_plan.h

struct FindInputOptions {
  std::string input;  // KP file or motion corpus .h5
  // Corpus input only: how its KP is extracted (a KP file holds its own).
  std::string device = "auto";
  Profile profile = Profile::paper;
  std::optional<double> threshold;
  int threads = 0;
  int64_t memory_budget = 256ll << 20;  // bytes read (and extracted) at once
};

// What the whole input holds, known before its first frame.
struct FindInputHeader {
  bool corpus = false;
  Profile profile = Profile::paper;
  double threshold = 1e-4;  // the extraction threshold of the classes
  double fps = 30.0;
  bool with_indicators = false;  // a corpus always has them
  std::vector<std::string> names;
  std::vector<int64_t> lengths;  // KP frames per sequence
};

// Frames [first_frame, first_frame + frames) of sequence `sequence`.
struct FindPiece {
  int64_t sequence = 0;
  int64_t first_frame = 0;
  int64_t frames = 0;
  bool last = false;                   // the sequence ends with it
  const int8_t* kp = nullptr;          // [frames, kNumPhrases]
  const float* indicators = nullptr;   // [frames, kNumPhrases] or null
  double height = 0.0;  // the sequence's standing height (kReferenceHeight for a KP file)
};

// An open input. Errors: "FILE: neither a KP file nor a motion corpus",
// and the readers' own.
class FindInput {
 public:
  explicit FindInput(FindInputOptions options);
  ~FindInput();
  FindInput(FindInput&&) noexcept;

  const FindInputHeader& header() const { return header_; }
  const FindInputOptions& options() const { return options_; }
  // Every piece of every sequence, in order; memory: one batch of
  // options.memory_budget at a time.
  void read(const std::function<void(const FindPiece&)>& piece) const;

 private:
  struct Readers;
  double corpus_height(int64_t n, const SequencePiece& first, const float* joints) const;
  FindInputOptions options_;
  FindInputHeader header_;
  std::unique_ptr<Readers> readers_;
};

}  // namespace kpe
