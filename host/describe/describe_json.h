// `kpe describe --json` written as the motions are described: a motion's
// runs and sentences go out one JSON value at a time, laid out as
// nlohmann's dump(2) lays out the whole, so that a description of millions
// of runs is never also held as a JSON tree (which took 5 GB for 24 M runs).
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "engine/describe/motion_description.h"
#include "engine/kp/catalog.h"

namespace kpe {

struct DescribedMotion;

// Per motion: {"name", "frames", "fps" (of the sequence: frames are in its
// rate), "criterion", ["height", "min_amplitude": {TYPE: metres or
// radians}] but under sign, ["described_frames", "max_runs"] when the run
// limit cut it, "runs": [{"phrase", "column", "sign", "text", "frames":
// [first, last], "seconds": [start, end], "magnitude", "amplitude" (null
// without indicators)}], "sentences": [{"frames", "seconds", "phrases"}]},
// in a JSON array.
class DescribeJsonWriter {
 public:
  // `write` takes each piece of the text in order.
  explicit DescribeJsonWriter(std::function<void(std::string_view)> write);
  void add(const Catalog& catalog, const DescribedMotion& motion);
  // Closes the array (an empty one is "[]").
  void finish();

 private:
  std::function<void(std::string_view)> write_;
  bool first_ = true;
};

}  // namespace kpe
