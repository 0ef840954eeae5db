// Encoding: packed sequences of input rows -> one mu (and logvar) row per
// sequence. One interface for every device, as Decoder is for decoding.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/encode/encoder_config.h"

namespace kpe::encode {

// A checked batch (see check_inputs): x [offsets.back(), input_dim] holds
// the rows of every sequence packed (sequence s owns rows offsets[s] ..
// offsets[s+1]-1, 1 to max_frames(config) of them), offsets [count + 1]
// starts at 0, labels [count] (actor) or empty.
struct EncodeBatch {
  std::span<const float> x;
  std::span<const int64_t> offsets;
  std::span<const int64_t> labels;

  int64_t count() const { return static_cast<int64_t>(offsets.size()) - 1; }
  int64_t frames() const { return offsets.empty() ? 0 : offsets.back(); }
};

class Encoder {
 public:
  virtual ~Encoder() = default;
  virtual std::string device_name() const = 0;
  virtual const EncoderConfig& config() const = 0;
  // mu and logvar: [batch.count(), d_model], row-major; logvar is not
  // written (and may be null) when the config has no logvar. A sequence's
  // rows do not depend on the other sequences of the batch.
  virtual void encode(const EncodeBatch& batch, float* mu, float* logvar) = 0;
};

// The offsets of sequences first .. first + count - 1 of `offsets`, from 0
// (a batch of them), into `out`.
void batch_offsets(std::span<const int64_t> offsets, int64_t first, int64_t count, std::vector<int64_t>& out);

// Throws InputError "CONTEXT: ..." unless x holds offsets.back() rows of
// input_dim finite values, offsets start at 0 and grow by 1 to
// max_frames(config) per sequence, and labels are given (0 .. num_classes-1,
// one per sequence) exactly when the encoder is class-conditional.
void check_inputs(const EncodeBatch& batch, const EncoderConfig& config, const std::string& context);
// The part of check_inputs that needs no rows: offsets and labels alone, so
// that a reader of a large file checks every sequence before it reads (and
// encodes) any. With `names` (one per sequence) messages name a sequence by
// its name, else by its index.
void check_sequences(std::span<const int64_t> offsets, std::span<const int64_t> labels, const EncoderConfig& config,
                     const std::string& context, std::span<const std::string> names = {});

}  // namespace kpe::encode
