// What a whole read of a dataset costs, checked before the read: a dataset's
// shape is only a declaration (a chunked dataset whose chunks were never
// written declares a billion values in a few hundred bytes, each read as the
// fill value), so readers that hold a dataset whole in memory size it from
// what the file stores, not from what the shape says.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>

namespace kpe {

// The product of `dims`, or -1 when it overflows int64 or when
// `bytes_per_value` times it overflows.
int64_t checked_value_count(std::span<const hsize_t> dims, uint64_t bytes_per_value);

// The values of `dataset` (`item` names it, e.g. "dataset '/offsets'"),
// checked for a whole read into memory of `bytes_per_value` bytes each:
// their count and bytes must not overflow, and the file must store them (a
// contiguous dataset its bytes, a chunked one a chunk for each part of the
// shape), but for at most 2^20 values (an unwritten last chunk, read as the
// fill value). InputError "CONTEXT: ITEM declares N values (shape [...]) but
// the file stores M of them" otherwise. The caller holds the HDF5 lock.
int64_t stored_value_count(hid_t dataset, uint64_t bytes_per_value, const std::string& context,
                           const std::string& item);

}  // namespace kpe
