#include "host/hdf5/metadata_probe.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "engine/base/format_bytes.h"
#include "engine/base/shown_text.h"
#include "host/hdf5/contained_call.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/variable_strings.h"

namespace kpe {
namespace {

// The probe's state in the child: where refusals go, and the inventory
// being sent (records of links, objects and, while they fit in `budget`
// bytes, variable-length strings; see append_* below). It is sent at the
// end, as a refusal must be the only thing a refusing child sends.
struct Walk {
  int out_fd;
  size_t budget;
  // The listing's own budget: a deep chain of groups has names whose total
  // grows with the square of its depth, so the link and object records
  // stop at that many bytes (the listing is then incomplete; no reader
  // relies on it being whole).
  size_t listing_budget;
  std::string sent;
  size_t string_bytes = 0;       // of `sent`, those of string records
  haddr_t object = HADDR_UNDEF;  // whose attributes are being read

  bool listing_full(size_t name_bytes) const {
    return sent.size() - string_bytes + name_bytes + 64 > listing_budget;
  }
};

// The records of the message, each led by its kind.
enum class Record : uint64_t { link = 1, object = 2, strings = 3 };

void append_link(Walk& walk, const char* name, H5L_type_t type) {
  if (walk.listing_full(std::strlen(name))) return;
  append_uint64(walk.sent, static_cast<uint64_t>(Record::link));
  append_string(walk.sent, name);
  append_uint64(walk.sent, static_cast<uint64_t>(type));
}

void append_object(Walk& walk, const InventoryObject& object) {
  if (walk.listing_full(object.name.size())) return;
  append_uint64(walk.sent, static_cast<uint64_t>(Record::object));
  append_uint64(walk.sent, object.address);
  append_string(walk.sent, object.name);
  append_uint64(walk.sent, static_cast<uint64_t>(object.type));
  append_uint64(walk.sent, static_cast<uint64_t>(static_cast<int64_t>(object.layout)));
  append_uint64(walk.sent, object.chunks);
}

[[noreturn]] void refuse(const Walk& walk, const std::string& message) {
  end_contained(walk.out_fd, ContainedExit::refused, message);
}

// After a failed call: a failed allocation is the memory limit at work,
// anything else is left to the in-process open.
void after_failure(Walk& walk) {
  end_if_out_of_memory(walk.out_fd);
  H5Eclear2(H5E_DEFAULT);
}

// Reads `points` values of `type` through `read` into memory of the
// matching native type, then frees what variable-length reads allocated.
template <class Read>
void read_whole(Walk& walk, hid_t type, hid_t space, hssize_t points, Read&& read) {
  if (points <= 0) return;
  const H5Handle mem_type(H5Tget_native_type(type, H5T_DIR_DEFAULT));
  if (!mem_type) return after_failure(walk);
  const size_t size = H5Tget_size(mem_type.get());
  // A damaged dataspace can claim 2^62 values: their size must not wrap.
  if (size == 0 || static_cast<size_t>(points) > SIZE_MAX / size)
    end_contained(walk.out_fd, ContainedExit::out_of_memory);
  std::vector<unsigned char> buffer;
  try {
    buffer.resize(static_cast<size_t>(points) * size);
  } catch (const std::bad_alloc&) {
    end_contained(walk.out_fd, ContainedExit::out_of_memory);
  } catch (const std::length_error&) {
    end_contained(walk.out_fd, ContainedExit::out_of_memory);
  }
  if (read(mem_type.get(), buffer.data()) < 0) return after_failure(walk);
  if (H5Tdetect_class(mem_type.get(), H5T_VLEN) > 0 || H5Tis_variable_str(mem_type.get()) > 0)
    H5Dvlen_reclaim(mem_type.get(), space, H5P_DEFAULT, buffer.data());
}

// Reads a variable-length string item whole as read_strings reads it (in
// string_memory_type), keeping its strings while they fit in the budget.
void read_variable_strings(Walk& walk, hid_t type, hssize_t points, const RawRead& read, const InventoryItem& item) {
  if (points <= 0) return;
  const size_t start = walk.sent.size();
  append_uint64(walk.sent, static_cast<uint64_t>(Record::strings));
  append_uint64(walk.sent, item.object);
  append_uint64(walk.sent, item.attribute.has_value());
  if (item.attribute) append_string(walk.sent, *item.attribute);
  append_uint64(walk.sent, static_cast<uint64_t>(points));
  const H5Handle mem_type = string_memory_type(type);
  // The budget is of string records only: what the others take grows with
  // the objects, which the probe has visited whole anyway.
  const size_t room = walk.budget > walk.string_bytes ? walk.budget - walk.string_bytes : 0;
  const StringsRead result = append_variable_strings(walk.out_fd, mem_type.get(), static_cast<size_t>(points), read,
                                                     start + std::min(room, SIZE_MAX - start), walk.sent);
  if (result == StringsRead::appended) {
    walk.string_bytes += walk.sent.size() - start;
    return;
  }
  walk.sent.resize(start);
  if (result == StringsRead::failed) after_failure(walk);
}

herr_t read_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  Walk& walk = *static_cast<Walk*>(data);
  const H5Handle attribute(H5Aopen(object, name, H5P_DEFAULT));
  if (!attribute) {
    after_failure(walk);
    return 0;
  }
  const H5Handle type(H5Aget_type(attribute.get()));
  const H5Handle space(H5Aget_space(attribute.get()));
  if (!type || !space) {
    after_failure(walk);
    return 0;
  }
  const hssize_t points = H5Sget_simple_extent_npoints(space.get());
  const RawRead read = [&](hid_t mem, void* buffer) { return H5Aread(attribute.get(), mem, buffer); };
  if (H5Tis_variable_str(type.get()) > 0)
    read_variable_strings(walk, type.get(), points, read, {walk.object, name});
  else
    read_whole(walk, type.get(), space.get(), points, read);
  return 0;
}

// Checks a dataset and reads its strings; notes its layout and chunks in `object`.
void check_dataset(Walk& walk, hid_t dataset, const std::string& item, InventoryObject& object) {
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  if (!dcpl) return after_failure(walk);
  const H5D_layout_t layout = H5Pget_layout(dcpl.get());
  object.layout = layout;
  if (layout == H5D_VIRTUAL)
    refuse(walk, item + " is a virtual dataset; kpe reads only data stored in the file itself (a missing "
                        "source file would read as zeros): copy it into a regular dataset, e.g. with h5py ds[...]");
  if (H5Pget_external_count(dcpl.get()) > 0)
    refuse(walk, item + " is stored in external raw files; kpe reads only data stored in the file itself (a "
                        "short external file would read as zeros): copy it into a regular dataset, e.g. with "
                        "h5py ds[...]");
  // A damaged dataspace can claim billions of values that the file does not
  // hold: reading them whole would take minutes and gigabytes.
  const H5Handle type(H5Dget_type(dataset));
  const H5Handle space(H5Dget_space(dataset));
  if (!type || !space) return after_failure(walk);
  const hssize_t points = H5Sget_simple_extent_npoints(space.get());
  if (layout == H5D_CONTIGUOUS && points > 0) {
    const double needed = static_cast<double>(points) * static_cast<double>(H5Tget_size(type.get()));
    const double stored = static_cast<double>(H5Dget_storage_size(dataset));
    if (stored < needed)
      refuse(walk, "damaged HDF5 file (" + item + " needs " + format_bytes(static_cast<uint64_t>(needed)) +
                       " for its shape but the file stores " + format_bytes(static_cast<uint64_t>(stored)) + ")");
  }
  if (layout == H5D_CHUNKED) {
    // The dataset's own dataspace: libhdf5 1.10 refuses H5S_ALL here, so
    // that an H5S_ALL call walks nothing.
    hsize_t chunks = 0;
    if (H5Dget_num_chunks(dataset, space.get(), &chunks) < 0) after_failure(walk);
    object.chunks = chunks;
  }
  // Strings (/names, /texts) are what kpe reads whole; numbers are read
  // in-process through the chunk index walked above.
  const RawRead read = [&](hid_t mem, void* buffer) {
    return H5Dread(dataset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
  };
  if (H5Tis_variable_str(type.get()) > 0)
    read_variable_strings(walk, type.get(), points, read, {walk.object, std::nullopt});
  else if (H5Tget_class(type.get()) == H5T_STRING || H5Tdetect_class(type.get(), H5T_VLEN) > 0)
    read_whole(walk, type.get(), space.get(), points, read);
}

// Links into other files (external links) would make kpe open a file this
// probe never saw.
herr_t check_link(hid_t, const char* name, const H5L_info_t* info, void* data) {
  Walk& walk = *static_cast<Walk*>(data);
  if (info->type != H5L_TYPE_HARD && info->type != H5L_TYPE_SOFT)
    refuse(walk, "link " + shown_text("/" + std::string(name)) +
                     " points into another file; kpe reads only data stored in the file itself");
  append_link(walk, name, info->type);
  return 0;
}

herr_t visit_object(hid_t file, const char* name, const H5O_info_t* info, void* data) {
  Walk& walk = *static_cast<Walk*>(data);
  const H5Handle object(H5Oopen(file, name, H5P_DEFAULT));
  if (!object) {
    after_failure(walk);
    return 0;
  }
  InventoryObject listed{info->addr, std::strcmp(name, ".") == 0 ? "" : name, info->type};
  const std::string item =
      std::string(info->type == H5O_TYPE_GROUP ? "group " : "dataset ") + shown_text("/" + listed.name);
  walk.object = info->addr;
  // read_attribute never fails the walk, so a failed walk is the library
  // unable to decode the object's attribute table. Every later walk of it
  // (info's listing, a decoder's attributes) would fail too, and the library
  // frees the half-built table on the way out, which crashes or not
  // depending on what memory held: refuse the file here, the same way on
  // every machine.
  if (H5Aiterate2(object.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, read_attribute, &walk) < 0) {
    end_if_out_of_memory(walk.out_fd);
    refuse(walk, "damaged HDF5 file (the attributes of " + item + " cannot be listed)");
  }
  if (info->type == H5O_TYPE_DATASET) check_dataset(walk, object.get(), item, listed);
  append_object(walk, listed);
  return 0;
}

// The inventory the child sent. Throws InputError when the message is cut
// short or holds what the child does not send.
Hdf5Inventory inventory_of(std::string_view message, const std::string& path) {
  const auto incomplete = [&] {
    return InputError(path + ": cannot check the HDF5 file (what the probe read came back incomplete)");
  };
  Hdf5Inventory inventory;
  for (size_t at = 0; at < message.size();) {
    const std::optional<uint64_t> kind = uint64_at(message, at);
    if (kind == static_cast<uint64_t>(Record::link)) {
      const std::optional<std::string> name = string_at(message, at);
      const std::optional<uint64_t> type = uint64_at(message, at);
      if (!name || !type) throw incomplete();
      inventory.links.push_back({*name, static_cast<H5L_type_t>(*type)});
    } else if (kind == static_cast<uint64_t>(Record::object)) {
      const std::optional<uint64_t> address = uint64_at(message, at);
      const std::optional<std::string> name = string_at(message, at);
      const std::optional<uint64_t> type = uint64_at(message, at), layout = uint64_at(message, at),
                                    chunks = uint64_at(message, at);
      if (!address || !name || !type || !layout || !chunks) throw incomplete();
      inventory.objects.push_back({*address, *name, static_cast<H5O_type_t>(*type),
                                   static_cast<H5D_layout_t>(static_cast<int64_t>(*layout)), *chunks});
    } else if (kind == static_cast<uint64_t>(Record::strings)) {
      const std::optional<uint64_t> object = uint64_at(message, at);
      const std::optional<uint64_t> is_attribute = uint64_at(message, at);
      std::optional<std::string> attribute;
      if (is_attribute.value_or(0) != 0) attribute = string_at(message, at);
      const std::optional<uint64_t> count = uint64_at(message, at);
      std::optional<std::vector<std::string>> strings;
      if (count) strings = strings_at(message, at, *count);
      if (!object || !is_attribute || (*is_attribute != 0 && !attribute) || !strings) throw incomplete();
      inventory.strings.emplace(InventoryItem{*object, std::move(attribute)}, std::move(*strings));
    } else {
      throw incomplete();
    }
  }
  return inventory;
}

}  // namespace

Hdf5Inventory probe_hdf5_metadata(const std::string& path, const ContainmentLimits& limits, bool keep_strings) {
  const std::string sent = run_contained(path, "its metadata", limits, [&](int out_fd) {
    // The rest of the memory limit is for reading the items, one at a time.
    Walk walk{out_fd, keep_strings ? limits.extra_bytes / 8 : 0, limits.extra_bytes / 8, {}};
    const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!file) return after_failure(walk);
    if (H5Lvisit(file.get(), H5_INDEX_NAME, H5_ITER_INC, check_link, &walk) < 0) after_failure(walk);
    if (H5Ovisit2(file.get(), H5_INDEX_NAME, H5_ITER_INC, visit_object, &walk, H5O_INFO_BASIC) < 0)
      after_failure(walk);
    send_to_parent(out_fd, walk.sent.data(), walk.sent.size());
  });
  return inventory_of(sent, path);
}

}  // namespace kpe
