// The numeric arrays of an .npz (a zip of .npy members), by member name
// without ".npy", widened to double: what body models and SMPL-family
// sequences are read from. Members of other dtypes (AMASS's `gender`
// string) are left out.
#pragma once

#include <filesystem>

#include "engine/import/named_arrays.h"

namespace kpe {

// The largest member an import inflates: a bound against zip bombs far
// above any real motion or body-model array.
inline constexpr uint64_t kMaxNpzMemberBytes = uint64_t{1} << 32;

// InputError naming the archive (and member) for a corrupt zip or .npy.
NamedArrays read_npz_arrays(const std::filesystem::path& path);

}  // namespace kpe
