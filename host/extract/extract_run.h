// `kpe extract`: corpus HDF5 -> KP HDF5 as a three-stage pipeline. A reader
// thread reads and conforms batch n+1 while the extractor computes batch n
// and a writer thread compresses and stores batch n-1. Bounded queues keep at
// most a few batches in memory, so a corpus larger than memory streams. The
// three stage threads are the stream; the parallel work of every stage
// (conformance, CPU extraction, chunk encoding) runs on one thread pool.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/kp/catalog.h"
#include "host/hdf5/kp_file.h"

namespace kpe {

struct ExtractRequest {
  std::string corpus;
  std::string output;
  std::string device = "auto";
  Profile profile = Profile::paper;
  std::optional<double> threshold;  // default: the profile's
  bool indicators = false;
  bool force = false;
  bool quiet = false;
  int64_t memory_budget = int64_t{256} << 20;  // bytes for all batches in flight
  KpCompression compression = KpCompression::scaleoffset;
  int threads = 0;  // threads of the pool (conformance, CPU extraction, chunk encoding); 0: all cores
};

struct ExtractSummary {
  int64_t sequences = 0, frames = 0, batches = 0;
  std::string device;
  double read_seconds = 0, compute_seconds = 0, write_seconds = 0, total_seconds = 0;
};

ExtractSummary run_extract(const ExtractRequest& request);

}  // namespace kpe
