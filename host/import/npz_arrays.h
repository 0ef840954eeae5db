// The numeric arrays of an .npz (a zip of .npy members), by member name
// without ".npy", widened to double: what body models and SMPL-family
// sequences are read from. Members of other dtypes (AMASS's `gender`
// string) are left out.
#pragma once

#include <cstdint>
#include <filesystem>

#include "engine/import/named_arrays.h"

namespace kpe {

// What the members of one .npz may inflate to, in all: kNpzInflationRatio
// times the archive's size, or kNpzInflationFloorBytes when that is more.
// A bound against zip bombs (deflate inflates zeros about 1,000 times)
// far above real arrays: np.savez stores members as they are, and the
// floats of motion and body models deflate by a few times at most.
inline constexpr uint64_t kNpzInflationRatio = 64;
inline constexpr uint64_t kNpzInflationFloorBytes = uint64_t{64} << 20;

// The bytes the members of an archive of `archive_bytes` may inflate to.
uint64_t npz_inflation_budget(uint64_t archive_bytes);

// InputError naming the archive (and member) for a corrupt zip or .npy, or
// members that inflate past npz_inflation_budget. Members are converted as
// they inflate: what this holds is the doubles.
NamedArrays read_npz_arrays(const std::filesystem::path& path);

}  // namespace kpe
