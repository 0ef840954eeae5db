// Picks the extraction path for a --device value: "cpu", "vulkan",
// "vulkan:N" or "auto" (a real GPU when one exists, otherwise the faster
// path on this machine).
#pragma once

#include <memory>
#include <string>

#include "engine/base/thread_pool.h"
#include "engine/kp/extract.h"

namespace kpe {

// The CPU path extracts on `pool`, which must outlive the extractor.
std::unique_ptr<Extractor> make_extractor(const std::string& device, const ExtractSettings& settings,
                                          ThreadPool& pool);

}  // namespace kpe
