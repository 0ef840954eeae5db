#include "host/hdf5/h5.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>

#include "engine/base/error.h"
#include "engine/base/utf8.h"
#include "host/hdf5/contained_call.h"
#include "host/hdf5/hdf5_inventory.h"
#include "host/hdf5/stored_values.h"
#include "host/hdf5/variable_strings.h"

namespace kpe {
namespace {

thread_local int lock_depth = 0;
// Per thread: in this thread-safe libhdf5 build each thread has its own
// error stack and its own printing setting, so every thread that calls HDF5
// (pool workers, pipeline stages) turns printing off at its first lock.
thread_local bool error_printing_off = false;

herr_t keep_innermost(unsigned n, const H5E_error2_t* err, void* out) {
  if (n == 0 && err->desc) *static_cast<std::string*>(out) = err->desc;
  return 0;
}

// libhdf5 describes a failed system call over several lines, listing every
// argument ("file write failed: time = ...\n, filename = ..., errno = 28,
// error message = 'No space left on device', buf = ..."): what failed and
// the system's words are kept, on one line.
std::string one_line(std::string detail) {
  const std::string marker = "error message = '";
  if (const size_t m = detail.find(marker); m != std::string::npos) {
    const size_t begin = m + marker.size();
    const size_t end = detail.find('\'', begin);
    detail = detail.substr(0, detail.find(':')) + ": " + detail.substr(begin, end - begin);
  }
  for (char& c : detail)
    if (c == '\n' || c == '\r') c = ' ';
  return detail;
}

H5Handle vlen_utf8_type() {
  H5Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

// Fixed-length strings end at the first NUL (null-terminated or padded)
// or are padded with spaces.
std::string trim_fixed(const char* chars, size_t size, H5T_str_t pad) {
  std::string s(chars, size);
  if (const size_t nul = s.find('\0'); nul != std::string::npos) s.resize(nul);
  if (pad == H5T_STR_SPACEPAD) s.erase(s.find_last_not_of(' ') + 1);
  return s;
}

// Reads `count` variable-length strings in a contained child, whose
// references into the global heap are what crashes libhdf5 on damaged files.
std::vector<std::string> read_variable_strings(hid_t mem_type, size_t count, const RawRead& read,
                                               const std::string& context, const std::string& item) {
  const std::string sent = run_contained(context, item, {}, [&](int out_fd) {
    std::string message;
    if (append_variable_strings(out_fd, mem_type, count, read, SIZE_MAX, message) == StringsRead::failed)
      end_contained(out_fd, ContainedExit::refused, "cannot read " + item + " (" + hdf5_error_detail() + ")");
    send_to_parent(out_fd, message.data(), message.size());
  });
  size_t at = 0;
  std::optional<std::vector<std::string>> strings = strings_at(sent, at, count);
  if (!strings || at != sent.size()) throw InputError(context + ": cannot read " + item + " (incomplete)");
  return std::move(*strings);
}

// A whole attribute (of `object`) or dataset (`object` itself, no
// attribute): a read whose strings the probe may have kept in `inventory`.
struct WholeItem {
  hid_t object;
  std::optional<std::string> attribute;
  Hdf5Inventory* inventory;
};

// Reads `count` strings stored as `file_type` through `read`: variable-length
// ones as the probe kept them for a `whole` item (see hdf5_inventory.h), else
// in a contained child; refuses any that is not valid UTF-8 (kpe copies names
// and captions to its outputs, where h5py decodes them as UTF-8).
std::vector<std::string> read_strings(hid_t file_type, size_t count, const RawRead& read, const std::string& context,
                                      const std::string& item, const std::optional<WholeItem>& whole) {
  if (H5Tget_class(file_type) != H5T_STRING)
    throw InputError(context + ": " + item + " must hold strings, not " + type_description(file_type));
  std::vector<std::string> out;
  if (count == 0) return out;
  const H5Handle mem_type = string_memory_type(file_type);
  if (H5Tis_variable_str(file_type) > 0) {
    std::optional<std::vector<std::string>> probed;
    if (whole && whole->inventory) probed = whole->inventory->take_strings(whole->object, whole->attribute, count);
    out = probed ? std::move(*probed) : read_variable_strings(mem_type.get(), count, read, context, item);
  } else {
    const size_t size = H5Tget_size(file_type);
    if (size != 0 && count > SIZE_MAX / size) throw InputError(context + ": " + item + " is too large to read");
    std::vector<char> chars(size * count);
    check_h5(read(mem_type.get(), chars.data()), context, "cannot read " + item, ErrorCategory::input);
    out.reserve(count);
    for (size_t i = 0; i < count; ++i)
      out.push_back(trim_fixed(chars.data() + i * size, size, H5Tget_strpad(file_type)));
  }
  for (size_t i = 0; i < out.size(); ++i)
    if (!is_valid_utf8(out[i]))
      throw InputError(context + ": " + item + (count > 1 ? " entry " + std::to_string(i) : "") +
                       " is not valid UTF-8");
  return out;
}

H5Handle open_attribute(hid_t obj, const std::string& name, const std::string& context) {
  if (!has_attribute(obj, name)) throw InputError(context + ": missing attribute '" + name + "'");
  return checked_h5(H5Aopen(obj, name.c_str(), H5P_DEFAULT), context,
                    "cannot open attribute '" + name + "'", ErrorCategory::input);
}

void require_single_value(hid_t attribute, const std::string& name, const std::string& context) {
  const H5Handle space(H5Aget_space(attribute));
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    throw InputError(context + ": attribute '" + name + "' must hold a single value");
}

H5Handle open_rank1_dataset(hid_t loc, const std::string& name, const std::string& context) {
  if (!has_link(loc, name)) throw InputError(context + ": missing dataset '/" + name + "'");
  H5Handle dataset = checked_h5(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), context,
                                "cannot open dataset '/" + name + "'", ErrorCategory::input);
  if (dataset_shape(dataset.get()).size() != 1)
    throw InputError(context + ": dataset '/" + name + "' must be one-dimensional");
  return dataset;
}

// A whole rank-1 dataset of integers (or, if `reals`, any numbers), which
// HDF5 converts to `mem_type`.
template <class T>
std::vector<T> read_numbers(hid_t loc, const std::string& name, const std::string& context,
                            hid_t mem_type, bool reals) {
  const H5Handle dataset = open_rank1_dataset(loc, name, context);
  const H5Handle type(H5Dget_type(dataset.get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && !(reals && cls == H5T_FLOAT))
    throw InputError(context + ": dataset '/" + name + "' must hold " +
                     (reals ? "numbers" : "integers") + ", not " + type_description(type.get()));
  std::vector<T> values(stored_value_count(dataset.get(), sizeof(T), context, "dataset '/" + name + "'"));
  if (values.empty()) return values;
  check_h5(H5Dread(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
           context, "cannot read dataset '/" + name + "'", ErrorCategory::input);
  return values;
}

}  // namespace

void skip_hdf5_cleanup_at_exit() { H5dont_atexit(); }

std::mutex& hdf5_mutex() {
  static std::mutex mutex;
  return mutex;
}

Hdf5Lock::Hdf5Lock() {
  if (lock_depth == 0) {
    hdf5_mutex().lock();
    if (!error_printing_off) {
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      error_printing_off = true;
    }
  }
  ++lock_depth;
}

Hdf5Lock::~Hdf5Lock() {
  if (--lock_depth == 0) hdf5_mutex().unlock();
}

H5Handle& H5Handle::operator=(H5Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.release();
  }
  return *this;
}

hid_t H5Handle::release() {
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  return id;
}

void H5Handle::reset() {
  if (id_ < 0) return;
  Hdf5Lock lock;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;  // already closed, or not ours to close
  }
  id_ = H5I_INVALID_HID;
}

std::string hdf5_error_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail.empty() ? "unknown HDF5 error" : one_line(detail);
}

void throw_error(ErrorCategory category, const std::string& message) {
  switch (category) {
    case ErrorCategory::input: throw InputError(message);
    case ErrorCategory::output: throw OutputError(message);
    case ErrorCategory::device: throw DeviceError(message);
    case ErrorCategory::usage: break;
  }
  throw Error(message);
}

void check_h5(herr_t status, const std::string& context, const std::string& what,
              ErrorCategory category) {
  if (status < 0) throw_error(category, context + ": " + what + " (" + hdf5_error_detail() + ")");
}

H5Handle checked_h5(hid_t id, const std::string& context, const std::string& what,
                    ErrorCategory category) {
  if (id < 0) throw_error(category, context + ": " + what + " (" + hdf5_error_detail() + ")");
  return H5Handle(id);
}

H5Handle create_hdf5_file(const std::string& path, const std::string& context, hsize_t user_block_bytes) {
  const H5Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  if (user_block_bytes > 0) H5Pset_userblock(fcpl.get(), user_block_bytes);
  return checked_h5(H5Fcreate(path.c_str(), H5F_ACC_EXCL, fcpl.get(), H5P_DEFAULT), context,
                    "cannot create '" + path + "'");
}

bool has_link(hid_t loc, const std::string& name) {
  // "." is the location itself (an object opened by address), which H5Lexists refuses.
  return name == "." || H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

bool has_attribute(hid_t obj, const std::string& name) {
  return H5Aexists(obj, name.c_str()) > 0;
}

std::vector<hsize_t> dataset_shape(hid_t dataset) {
  const H5Handle space(H5Dget_space(dataset));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

int64_t chunk_row_bytes(hid_t dataset) {
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED) return 0;
  const std::vector<hsize_t> shape = dataset_shape(dataset);
  std::vector<hsize_t> chunk(shape.size());
  if (shape.empty() || H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) !=
                           static_cast<int>(chunk.size()))
    return 0;
  const H5Handle type(H5Dget_type(dataset));
  int64_t bytes = static_cast<int64_t>(H5Tget_size(type.get()));
  for (size_t d = 0; d < chunk.size(); ++d) {
    bytes *= static_cast<int64_t>(chunk[d]);
    if (d > 0) bytes *= static_cast<int64_t>((shape[d] + chunk[d] - 1) / chunk[d]);
  }
  return bytes;
}

H5Handle open_row_dataset(hid_t file, const char* name, const std::string& context, int64_t& cache_bytes) {
  // Hash slots of the cache: a prime well above the chunks of one row of them.
  constexpr size_t kReadCacheSlots = 1021;
  const auto open = [&](hid_t dapl) {
    return checked_h5(H5Dopen2(file, name, dapl), context, std::string("cannot open dataset '/") + name + "'",
                      ErrorCategory::input);
  };
  {
    // Closed before the second open: a dataset opened twice shares one cache.
    const H5Handle probe = open(H5P_DEFAULT);
    cache_bytes = chunk_row_bytes(probe.get());
  }
  const H5Handle dapl(H5Pcreate(H5P_DATASET_ACCESS));
  H5Pset_chunk_cache(dapl.get(), kReadCacheSlots, static_cast<size_t>(cache_bytes), 1.0);
  return open(dapl.get());
}

std::vector<std::string> dataset_filters(hid_t dataset) {
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  std::vector<std::string> names;
  const int count = H5Pget_nfilters(dcpl.get());
  for (int i = 0; i < count; ++i) {
    unsigned flags = 0, config = 0;
    size_t values = 0;
    const H5Z_filter_t id = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &values,
                                           nullptr, 0, nullptr, &config);
    switch (id) {
      case H5Z_FILTER_DEFLATE: names.push_back("deflate"); break;
      case H5Z_FILTER_SHUFFLE: names.push_back("shuffle"); break;
      case H5Z_FILTER_FLETCHER32: names.push_back("fletcher32"); break;
      case H5Z_FILTER_SZIP: names.push_back("szip"); break;
      case H5Z_FILTER_NBIT: names.push_back("nbit"); break;
      case H5Z_FILTER_SCALEOFFSET: names.push_back("scaleoffset"); break;
      default: names.push_back("filter " + std::to_string(id)); break;
    }
  }
  return names;
}

std::string type_description(hid_t type) {
  const size_t bits = H5Tget_size(type) * 8;
  switch (H5Tget_class(type)) {
    case H5T_INTEGER:
      return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
    case H5T_FLOAT: return "float" + std::to_string(bits);
    case H5T_STRING: {
      const std::string cset = H5Tget_cset(type) == H5T_CSET_UTF8 ? "utf-8" : "ascii";
      if (H5Tis_variable_str(type) > 0) return "string (variable, " + cset + ")";
      return "string (fixed " + std::to_string(bits / 8) + ", " + cset + ")";
    }
    case H5T_COMPOUND: return "compound";
    case H5T_ENUM: return "enum";
    case H5T_VLEN: return "variable-length sequence";
    case H5T_ARRAY: return "array";
    case H5T_OPAQUE: return "opaque";
    case H5T_BITFIELD: return "bitfield";
    case H5T_REFERENCE: return "reference";
    default: return "unknown type";
  }
}

std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& context,
                                  Hdf5Inventory* inventory) {
  const H5Handle attribute = open_attribute(obj, name, context);
  require_single_value(attribute.get(), name, context);
  const H5Handle type(H5Aget_type(attribute.get()));
  const RawRead read = [&](hid_t mem, void* buf) { return H5Aread(attribute.get(), mem, buf); };
  return read_strings(type.get(), 1, read, context, "attribute '" + name + "'", WholeItem{obj, name, inventory}).front();
}

std::optional<std::string> read_optional_string_attribute(hid_t obj, const std::string& name,
                                                          const std::string& context, Hdf5Inventory* inventory) {
  if (!has_attribute(obj, name)) return std::nullopt;
  return read_string_attribute(obj, name, context, inventory);
}

double read_number_attribute(hid_t obj, const std::string& name, const std::string& context) {
  const H5Handle attribute = open_attribute(obj, name, context);
  require_single_value(attribute.get(), name, context);
  const H5Handle type(H5Aget_type(attribute.get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT)
    throw InputError(context + ": attribute '" + name + "' must be a number, not " +
                     type_description(type.get()));
  double value = 0;
  check_h5(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), context,
           "cannot read attribute '" + name + "'", ErrorCategory::input);
  return value;
}

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value,
                            const std::string& context) {
  const H5Handle type = vlen_utf8_type();
  const H5Handle space(H5Screate(H5S_SCALAR));
  const H5Handle attribute =
      checked_h5(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 context, "cannot create attribute '" + name + "'");
  const char* chars = value.c_str();
  check_h5(H5Awrite(attribute.get(), type.get(), &chars), context,
           "cannot write attribute '" + name + "'");
}

void write_double_attribute(hid_t obj, const std::string& name, double value,
                            const std::string& context) {
  const H5Handle space(H5Screate(H5S_SCALAR));
  const H5Handle attribute = checked_h5(
      H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
      context, "cannot create attribute '" + name + "'");
  check_h5(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value), context,
           "cannot write attribute '" + name + "'");
}

std::vector<std::string> read_string_dataset(hid_t loc, const std::string& name, const std::string& context,
                                             Hdf5Inventory* inventory) {
  const H5Handle dataset = open_rank1_dataset(loc, name, context);
  const H5Handle type(H5Dget_type(dataset.get()));
  const RawRead read = [&](hid_t mem, void* buf) {
    return H5Dread(dataset.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  };
  // Each string costs its std::string at least, and a fixed-length one its bytes.
  const size_t count = stored_value_count(dataset.get(), std::max(H5Tget_size(type.get()), sizeof(std::string)),
                                          context, "dataset '/" + name + "'");
  return read_strings(type.get(), count, read, context, "dataset '/" + name + "'", WholeItem{dataset.get(), {}, inventory});
}

hsize_t rank1_dataset_size(hid_t loc, const std::string& name, const std::string& context) {
  return dataset_shape(open_rank1_dataset(loc, name, context).get())[0];
}

std::vector<std::string> read_string_dataset_slice(hid_t loc, const std::string& name, hsize_t first,
                                                   hsize_t count, const std::string& context) {
  const H5Handle dataset = open_rank1_dataset(loc, name, context);
  const hsize_t size = dataset_shape(dataset.get())[0];
  if (first > size || count > size - first)
    throw InputError(context + ": dataset '/" + name + "' holds " + std::to_string(size) + " values, fewer than " +
                     std::to_string(first + count));
  const H5Handle type(H5Dget_type(dataset.get()));
  const H5Handle file_space(H5Dget_space(dataset.get()));
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &first, nullptr, &count, nullptr);
  const H5Handle mem_space(H5Screate_simple(1, &count, nullptr));
  const RawRead read = [&](hid_t mem, void* buf) {
    return H5Dread(dataset.get(), mem, mem_space.get(), file_space.get(), H5P_DEFAULT, buf);
  };
  return read_strings(type.get(), count, read, context, "dataset '/" + name + "'", std::nullopt);
}

H5Handle string_memory_type(hid_t file_type) {
  H5Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_cset(type.get(), H5Tget_cset(file_type));
  if (H5Tis_variable_str(file_type) > 0) {
    H5Tset_size(type.get(), H5T_VARIABLE);
  } else {
    H5Tset_size(type.get(), H5Tget_size(file_type));
    H5Tset_strpad(type.get(), H5Tget_strpad(file_type));
  }
  return type;
}

void write_string_dataset(hid_t loc, const std::string& name, std::span<const std::string> values,
                          const std::string& context) {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& v : values) pointers.push_back(v.c_str());
  const H5Handle type = vlen_utf8_type();
  write_vector_dataset(loc, name, type.get(), type.get(), pointers.data(), pointers.size(), context);
}

void write_vector_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                          const void* data, hsize_t count, const std::string& context) {
  const H5Handle space(H5Screate_simple(1, &count, nullptr));
  const H5Handle dataset = checked_h5(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      context, "cannot create dataset '/" + name + "'");
  if (count == 0) return;
  check_h5(H5Dwrite(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), context,
           "cannot write dataset '/" + name + "'");
}

std::vector<int64_t> read_int64_dataset(hid_t loc, const std::string& name,
                                        const std::string& context) {
  return read_numbers<int64_t>(loc, name, context, H5T_NATIVE_INT64, false);
}

std::vector<double> read_float64_dataset(hid_t loc, const std::string& name,
                                         const std::string& context) {
  return read_numbers<double>(loc, name, context, H5T_NATIVE_DOUBLE, true);
}

namespace {

herr_t collect_name(const char* name, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> member_names(hid_t group) {
  std::vector<std::string> names;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
             [](hid_t, const char* name, const H5L_info_t*, void* out) { return collect_name(name, out); }, &names);
  return names;
}

std::vector<std::string> attribute_names(hid_t object) {
  std::vector<std::string> names;
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, nullptr,
              [](hid_t, const char* name, const H5A_info_t*, void* out) { return collect_name(name, out); }, &names);
  return names;
}

}  // namespace kpe
