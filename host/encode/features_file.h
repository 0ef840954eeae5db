// Features to encode (HDF5), in one of the layouts kpe writes or reads:
//   /x        number  [frames, input_dim]  the rows of every sequence, packed
//   /offsets  int64   [N + 1]              sequence n is rows offsets[n] .. offsets[n+1]-1
//   /names    strings [N]                  optional (sequences are then named by index)
//   /labels   int64   [N]                  optional; an actor encoder needs them (its
//                                          classes); they pass to the output as /y
// In place of /x: /out, so that the output of `kpe decode` re-encodes; for
// an encoder of input_kind kp, /kp int8 classes read as float: a KP file
// (`kpe extract`, host/hdf5/kp_file.h) or a KP decoder's output.
// Everything but the rows is read and checked on open (the offsets against
// the rows and the encoder: 1 to max_frames frames each; the labels), so a
// bad file stops a run before it writes anything; the rows are read a batch
// of sequences at a time, so memory follows the batch, not the file. Errors
// are InputErrors naming the file and the item.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/encode/encoder_config.h"

namespace kpe {

class FeaturesFile {
 public:
  FeaturesFile(const std::string& path, const encode::EncoderConfig& config);
  ~FeaturesFile();
  FeaturesFile(const FeaturesFile&) = delete;
  FeaturesFile& operator=(const FeaturesFile&) = delete;

  const std::string& path() const;
  // "/x", "/out" or "/kp": where the rows come from.
  const std::string& rows_item() const;
  int64_t count() const;
  const std::vector<int64_t>& offsets() const;  // [count + 1]
  const std::vector<std::string>& names() const;  // [count]
  const std::vector<int64_t>& labels() const;   // [count], or empty without /labels
  bool has_labels() const;

  // The rows of sequences first .. first + count - 1, [their frames,
  // input_dim] row-major, each a finite number (/kp: a class -1, 0 or 1).
  std::vector<float> read_sequences(int64_t first, int64_t count) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kpe
