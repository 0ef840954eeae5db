// The numeric arrays of an .npz (a zip of .npy members), by member name
// without ".npy", widened to double: what body models and SMPL-family
// sequences are read from. Members of other dtypes (AMASS's `gender`
// string) are left out.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "engine/import/named_arrays.h"
#include "engine/io/npy.h"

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

// Calls `take(member name without ".npy", array)` for each numeric member,
// in name order, converted to T as it inflates: what a member costs is
// its values as T. InputError naming the archive (and member) for a corrupt
// zip or .npy, or members that inflate past npz_inflation_budget.
template <class T>
void read_npz_members(const std::filesystem::path& path,
                      const std::function<void(std::string name, NpyArray<T> array)>& take);

extern template void read_npz_members<float>(const std::filesystem::path&,
                                             const std::function<void(std::string, NpyArray<float>)>&);
extern template void read_npz_members<double>(const std::filesystem::path&,
                                              const std::function<void(std::string, NpyArray<double>)>&);

// Every numeric member as doubles (body models, SMPL-family parameters).
NamedArrays read_npz_arrays(const std::filesystem::path& path);

}  // namespace kpe
