// What the metadata probe (metadata_probe.h) found in an HDF5 input: its
// links, its objects with their dataset layouts and chunk index sizes, and
// the variable-length strings it read whole. A value: open_hdf5_file
// (hdf5_input.h) returns it beside the file it opened right after the probe,
// and the string readers of h5.h take it as an argument, so that a string
// the probe read is not read again in a contained child of its own (a fork
// per read was most of what opening a small file cost).
//
// Never stale: once bound to the open that follows the probe, strings are
// given only to reads of objects in that very open (HDF5's serial number of
// an open file, never reused in a process), bound only when nothing else in
// the process had the file open (HDF5 would share that other open's state,
// perhaps older than what the probe read, with this one), and given only
// while the file is the one the probe read: device, inode, size and the
// modification and change times as they were before the probe (a file
// rewritten within the file system's timestamp granularity and at the same
// size is beyond what this can see, and beyond what the probe itself
// protects against).
//
// Bounded: the probe keeps at most an eighth of its memory limit of strings,
// a read takes its strings out (moved, not copied), and what nobody read
// goes with the inventory, which its reader drops once the file is read.
//
// The caller holds the HDF5 lock.
#pragma once

#include <hdf5.h>
#include <sys/stat.h>

#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace kpe {

// A link of the file, by its path from the root ("names", "import_errors/reasons").
struct InventoryLink {
  std::string name;
  H5L_type_t type = H5L_TYPE_HARD;  // hard or soft: the probe refuses any other
};

// A group or dataset, named by the address of its header in the file.
struct InventoryObject {
  haddr_t address = HADDR_UNDEF;
  std::string name;  // the path it was first reached by
  H5O_type_t type = H5O_TYPE_GROUP;
  H5D_layout_t layout = H5D_LAYOUT_ERROR;  // datasets: compact, contiguous or chunked
  uint64_t chunks = 0;                     // chunked datasets: the chunks its index lists
};

// Whose strings: a dataset's values or an attribute's, of the object at `object`.
struct InventoryItem {
  haddr_t object = HADDR_UNDEF;
  std::optional<std::string> attribute;  // nullopt: the dataset's own values
  auto operator<=>(const InventoryItem&) const = default;
};

class Hdf5Inventory {
 public:
  // At most an eighth of the probe's memory limit of them (a listing
  // longer than that is cut; no reader relies on it being whole).
  std::vector<InventoryLink> links;
  std::vector<InventoryObject> objects;
  std::map<InventoryItem, std::vector<std::string>> strings;

  // Binds the strings to the open `file`, made read-only right after the
  // probe of a file whose status was `before`; drops them when the file
  // changed since or is open elsewhere in the process.
  void bind(hid_t file, const struct stat& before);

  // The `count` strings of `attribute` of `object` (nullopt: the dataset
  // `object` itself), handed over; nullopt when none are kept for it, when
  // `object` is not in the bound open, or when the file changed since the
  // probe (all are dropped then).
  std::optional<std::vector<std::string>> take_strings(hid_t object, const std::optional<std::string>& attribute,
                                                       size_t count);

 private:
  bool bound_ = false;
  unsigned long fileno_ = 0;  // HDF5's serial number of the bound open
  int fd_ = -1;               // the descriptor HDF5 reads it through
  struct stat before_ {};
};

}  // namespace kpe
