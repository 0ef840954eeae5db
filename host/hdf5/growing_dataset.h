// Rank-1 datasets that grow in place: chunked with an unlimited extent, so a
// file that is checkpointed again and again (a resumable corpus) writes only
// the values added since the last checkpoint. Caller holds the HDF5 lock.
#pragma once

#include <hdf5.h>

#include <span>
#include <string>
#include <vector>

namespace kpe {

// Makes `name` (created chunked and extendible when absent) hold `count`
// values of `file_type`, writing values [from, count) from `data` (all
// `count` values, in `mem_type`); the values before `from` are already there.
void grow_vector_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                         const void* data, hsize_t from, hsize_t count, const std::string& context);

// The same for variable-length UTF-8 strings (as write_string_dataset writes).
void grow_string_dataset(hid_t loc, const std::string& name, std::span<const std::string> values,
                         hsize_t from, const std::string& context);

}  // namespace kpe
