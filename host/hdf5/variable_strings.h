// Variable-length strings on their way out of a contained child (see
// contained_call.h): their references into the global heap are what crashes
// libhdf5 on damaged files, so only children follow them, and the values
// travel to the parent through the pipe. One format for both senders, the
// string reads of h5.cpp and the metadata probe: numbers as uint64, strings
// as their length then their bytes.
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kpe {

// Reads an attribute or (a selection of) a dataset into `buffer`, as
// `mem_type`: the H5Aread or H5Dread a caller binds.
using RawRead = std::function<herr_t(hid_t mem_type, void* buffer)>;

void append_uint64(std::string& message, uint64_t value);
void append_string(std::string& message, std::string_view value);

enum class StringsRead { appended, too_long, failed };

// In a contained child: reads `count` variable-length strings through `read`
// into memory of `mem_type` (a variable-length string type) and appends them
// to `message` as `count` strings, frees what the read allocated, and says
//   appended  done
//   too_long  `message` would have grown past `max_size` bytes: left as it was
//   failed    the read failed (HDF5's error stack says why): left as it was
// Ends the child with out_of_memory when the memory limit refused what the
// read or the message needed.
StringsRead append_variable_strings(int out_fd, hid_t mem_type, size_t count, const RawRead& read,
                                    size_t max_size, std::string& message);

// In the parent: what `message` holds at `at`, moving `at` past it; nullopt
// when the message ends first.
std::optional<uint64_t> uint64_at(std::string_view message, size_t& at);
std::optional<std::string> string_at(std::string_view message, size_t& at);
std::optional<std::vector<std::string>> strings_at(std::string_view message, size_t& at, size_t count);

}  // namespace kpe
