// What an HDF5 file holds, for `kpe info`: its kind (corpus, KP or other
// HDF5), every root dataset with type, shape, layout, filters and sizes,
// the root attributes, and for corpus and KP files a summary of their
// content (or the problem that makes them unreadable for kpe).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace kpe {

// {"path", "kind": "corpus" | "kp" | "hdf5", "file_bytes", "datasets": [...],
//  "attributes": {...}, and "summary": {...} or "problem": "..."}.
// Throws kpe::Error when the path is not a readable HDF5 file.
nlohmann::json describe_h5(const std::string& path);

// The same as text for people, a few lines.
std::string describe_h5_text(const std::string& path);

}  // namespace kpe
