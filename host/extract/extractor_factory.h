// Picks the extraction path for a --device value: "cpu", "vulkan",
// "vulkan:N" or "auto" (a real GPU when one exists, otherwise the faster
// path on this machine).
#pragma once

#include <memory>
#include <string>

#include "engine/kp/extract.h"

namespace kpe {

std::unique_ptr<Extractor> make_extractor(const std::string& device, const ExtractSettings& settings,
                                          int cpu_threads);

}  // namespace kpe
