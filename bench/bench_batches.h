// What the model benchmarks (bench_decode, bench_encode) share: their common
// options, random weights of a model's shapes, and the timing of one batch
// repeated for a minimum time.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/error.h"
#include "engine/decode/decoder_weights.h"
#include "host/vulkan/context.h"

namespace kpe_bench {

struct BatchOptions {
  std::vector<int64_t> batches;
  int64_t frames = 120;
  int threads = 2;
  double min_seconds = 1.0;
  int64_t chunk_frames = 0;
};

// Reads the option at argv[i] (and its value, advancing i) when it is one of
// --batches, --frames, --threads, --chunk-frames, --seconds; false otherwise.
inline bool read_batch_option(int argc, char** argv, int& i, BatchOptions& o) {
  const std::string a = argv[i];
  if (i + 1 >= argc) return false;
  if (a == "--batches") {
    std::stringstream list(argv[++i]);
    for (std::string item; std::getline(list, item, ',');) o.batches.push_back(std::stoll(item));
  } else if (a == "--frames") {
    o.frames = std::stoll(argv[++i]);
  } else if (a == "--threads") {
    o.threads = std::stoi(argv[++i]);
  } else if (a == "--chunk-frames") {
    o.chunk_frames = std::stoll(argv[++i]);
  } else if (a == "--seconds") {
    o.min_seconds = std::stod(argv[++i]);
  } else {
    return false;
  }
  return true;
}

constexpr int kSkipped = 77;  // CTest's SKIP_RETURN_CODE

// The Vulkan device named by `device` ("vulkan", "vulkan:N"). Without one the
// benchmark `name` exits 77 (skipped), or 1 when the CI environment variable
// is set (CI has lavapipe, so a missing device there is a failure).
inline std::unique_ptr<kpe::vk::Context> open_device_or_exit(const std::string& device, const char* name) {
  try {
    return kpe::vk::Context::create(device);
  } catch (const kpe::Error& e) {
    if (const char* ci = std::getenv("CI"); ci != nullptr && *ci != '\0') {
      std::fprintf(stderr, "%s: %s (CI is set, so a missing device is a failure)\n", name, e.what());
      std::exit(1);
    }
    std::printf("%s: skipped: %s (set CI=1 to make this a failure)\n", name, e.what());
    std::exit(kSkipped);
  }
}

// Normal values of a fan-in scale for matrices, 0.1 for vectors and tables,
// LayerNorm gains 1: a model of the given shapes whose activations stay in range.
inline std::map<std::string, kpe::decode::Tensor> random_tensors(
    const std::vector<std::pair<std::string, std::vector<int64_t>>>& shapes) {
  std::map<std::string, kpe::decode::Tensor> out;
  std::mt19937 rng(7);
  for (const auto& [name, shape] : shapes) {
    const double scale = shape.size() == 2 ? 1.0 / std::sqrt(double(shape[1])) : 0.1;
    std::normal_distribution<float> normal(0.0f, static_cast<float>(scale));
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    kpe::decode::Tensor t{shape, std::vector<float>(n)};
    for (float& v : t.values) v = normal(rng);
    if (name.find("norm") != std::string::npos && name.ends_with("weight")) std::fill(t.values.begin(), t.values.end(), 1.0f);
    out[name] = std::move(t);
  }
  return out;
}

// Runs `run` once to warm up, then until min_seconds have passed; returns
// the runs and the seconds they took.
template <typename Run>
std::pair<int64_t, double> timed_runs(double min_seconds, Run&& run) {
  using Clock = std::chrono::steady_clock;
  run();
  int64_t runs = 0;
  double elapsed = 0;
  const auto t0 = Clock::now();
  do {
    run();
    ++runs;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < min_seconds);
  return {runs, elapsed};
}

}  // namespace kpe_bench
