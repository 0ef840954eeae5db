// The small HDF5 toolkit the I/O layer is built on: an owning handle for
// hid_t, the one lock every HDF5 call takes, and readers/writers for the
// string and number attributes and string datasets that h5py and we write.
//
// The Debian libhdf5 is the serial build; its thread-safe option only
// serialises single calls (and keeps error stacks per thread), so every HDF5
// call in this layer runs while the calling thread holds hdf5_mutex()
// (through Hdf5Lock). Functions below that take a hid_t expect the caller to
// hold it; the classes in the other headers take it themselves.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/base/error.h"

namespace kpe {

class Hdf5Inventory;

// Keeps libhdf5 from closing, at process exit, the files still open. A file
// whose close failed (a full disk) is left half-closed by libhdf5 1.10, and
// closing it again at exit crashes; every file kpe finishes is closed by its
// writer, and an unfinished output is removed anyway. A program calls it
// before any other HDF5 call.
void skip_hdf5_cleanup_at_exit();

// The process-wide lock for all HDF5 calls.
std::mutex& hdf5_mutex();

// Holds hdf5_mutex() for its lifetime. Nested locks on one thread are
// allowed (only the outermost locks), so a locked function may close
// handles or call other locked functions. A thread's first lock also turns
// off HDF5's own error printing for that thread: failures become kpe::Error
// messages instead.
class Hdf5Lock {
 public:
  Hdf5Lock();
  ~Hdf5Lock();
  Hdf5Lock(const Hdf5Lock&) = delete;
  Hdf5Lock& operator=(const Hdf5Lock&) = delete;
};

// Owns one HDF5 identifier (file, dataset, dataspace, datatype, attribute,
// group or property list) and closes it with the matching H5?close, under
// the lock. Never wrap predefined identifiers such as H5T_NATIVE_INT.
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(hid_t id) : id_(id) {}
  ~H5Handle() { reset(); }
  H5Handle(H5Handle&& other) noexcept : id_(other.release()) {}
  H5Handle& operator=(H5Handle&& other) noexcept;
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  explicit operator bool() const { return valid(); }
  hid_t release();
  void reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// The most specific message on HDF5's error stack ("truncated file: eof =
// ...", "file write failed: No space left on device") on one line, then
// clears the stack; "unknown HDF5 error" when it is empty.
std::string hdf5_error_detail();

// Throws the Error subclass of `category` (InputError, OutputError, ...), so
// that callers can catch by type whatever category a layer decided on.
[[noreturn]] void throw_error(ErrorCategory category, const std::string& message);

// Throws "CONTEXT: WHAT (HDF5 DETAIL)" when status < 0, as an OutputError
// unless the call read an input (ErrorCategory::input).
void check_h5(herr_t status, const std::string& context, const std::string& what,
              ErrorCategory category = ErrorCategory::output);
// Wraps id in a handle; throws like check_h5 when it is negative.
H5Handle checked_h5(hid_t id, const std::string& context, const std::string& what,
                    ErrorCategory category = ErrorCategory::output);

// --- Files (caller holds the lock) ---

// Inputs are opened by open_hdf5_file (hdf5_input.h), which probes them first.
// Creates a new file at `path`, failing if it exists, with a user block of
// `user_block_bytes` (0, or a power of 2 from 512) that HDF5 leaves alone.
H5Handle create_hdf5_file(const std::string& path, const std::string& context, hsize_t user_block_bytes = 0);

// --- Inspection (caller holds the lock) ---

// Whether `name` leads somewhere from `loc`; "." (`loc` itself) always does.
bool has_link(hid_t loc, const std::string& name);
// The names of a group's members and of an object's attributes, in name order.
std::vector<std::string> member_names(hid_t group);
std::vector<std::string> attribute_names(hid_t object);
bool has_attribute(hid_t obj, const std::string& name);
std::vector<hsize_t> dataset_shape(hid_t dataset);
// Bytes of one row of chunks of a chunked dataset (a chunk's extent along
// the first dimension, every chunk across the others), in the file's type:
// what a chunk cache holds inflated so that reads of consecutive row ranges
// decode each chunk once (the chunk a range ends in is where the next
// starts). 0 for a dataset that is not chunked.
int64_t chunk_row_bytes(hid_t dataset);
// Opens /NAME of `file` for reads of consecutive row ranges, with a chunk
// cache of one row of its chunks (chunk_row_bytes): enough to decode each
// chunk once, and no more; `cache_bytes` tells how much (0 when it is not
// chunked). InputError when it cannot be opened.
H5Handle open_row_dataset(hid_t file, const char* name, const std::string& context, int64_t& cache_bytes);
// Filter names of a chunked dataset's pipeline, in order: "scaleoffset",
// "deflate", "shuffle", "fletcher32", "nbit", "szip" or "filter ID".
std::vector<std::string> dataset_filters(hid_t dataset);
// "int8", "float32", "uint64", "string (variable, utf-8)", "compound", ...
std::string type_description(hid_t type);

// --- Attributes (caller holds the lock; `context` names the file) ---
// Readers throw InputError, writers OutputError. The readers of whole string
// items take `inventory`: what the probe of the input found (hdf5_input.h),
// whose strings they take instead of reading them in a contained child of
// their own; nullptr for a file opened without a probe (kpe's own partial
// outputs), whose variable-length items each have their child.

// Reads a scalar or one-element string attribute, variable or fixed length.
// String readers refuse text that is not valid UTF-8.
std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& context,
                                  Hdf5Inventory* inventory);
// Reads a scalar or one-element integer or floating-point attribute.
double read_number_attribute(hid_t obj, const std::string& name, const std::string& context);
std::optional<std::string> read_optional_string_attribute(hid_t obj, const std::string& name,
                                                          const std::string& context, Hdf5Inventory* inventory);

// Writes a scalar variable-length UTF-8 string attribute (as h5py does).
void write_string_attribute(hid_t obj, const std::string& name, const std::string& value,
                            const std::string& context);
void write_double_attribute(hid_t obj, const std::string& name, double value,
                            const std::string& context);

// --- String datasets (caller holds the lock) ---

// Reads a rank-1 string dataset, variable or fixed length, any charset.
std::vector<std::string> read_string_dataset(hid_t loc, const std::string& name, const std::string& context,
                                             Hdf5Inventory* inventory);
// Reads strings [first, first + count) of one (InputError when it holds
// fewer), or the first `count`: a part of a dataset too large to hold whole,
// each part in a contained child.
std::vector<std::string> read_string_dataset_slice(hid_t loc, const std::string& name, hsize_t first,
                                                   hsize_t count, const std::string& context);
inline std::vector<std::string> read_string_dataset_head(hid_t loc, const std::string& name, hsize_t count,
                                                         const std::string& context) {
  return read_string_dataset_slice(loc, name, 0, count, context);
}
// The length of a rank-1 dataset (InputError when it is missing or not rank 1).
hsize_t rank1_dataset_size(hid_t loc, const std::string& name, const std::string& context);
// The memory type that reads strings stored as `file_type` without
// conversion: same length kind and charset (HDF5 refuses to convert between
// charsets).
H5Handle string_memory_type(hid_t file_type);
// Writes a rank-1 variable-length UTF-8 string dataset.
void write_string_dataset(hid_t loc, const std::string& name, std::span<const std::string> values,
                          const std::string& context);

// --- Numeric datasets (caller holds the lock) ---

// Creates a contiguous rank-1 dataset of `file_type` and writes `count`
// values of `mem_type` from `data`.
void write_vector_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                          const void* data, hsize_t count, const std::string& context);
// Reads a whole rank-1 integer dataset as int64 (HDF5 converts the type).
std::vector<int64_t> read_int64_dataset(hid_t loc, const std::string& name,
                                        const std::string& context);
// Reads a whole rank-1 integer or floating-point dataset as float64.
std::vector<double> read_float64_dataset(hid_t loc, const std::string& name,
                                         const std::string& context);

}  // namespace kpe
