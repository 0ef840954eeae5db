// `kpe info --names`: the sequence names of a corpus or KP file, the keys
// `describe --name` and the KPG reports use, handed over in file order a
// slice at a time, so that a file of millions of names is never held whole.
#pragma once

#include <functional>
#include <string>

namespace kpe {

// Names read from /names at once.
inline constexpr int64_t kNamesPerSlice = 65536;

// Calls `each` with every name of /names in order. Throws InputError when the
// file is not HDF5, is neither a corpus (/joints) nor a KP file (/kp), or has
// no readable rank-1 /names. Memory: a slice of names (the metadata probe,
// metadata_probe.h, reads them in its child and keeps none for this read).
void for_each_sequence_name(const std::string& path, const std::function<void(const std::string&)>& each);

}  // namespace kpe
