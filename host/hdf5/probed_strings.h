// The variable-length strings the metadata probe read (metadata_probe.h),
// kept for the reads of the file open_hdf5_file opens right after it:
// read_string_attribute and read_string_dataset take them from here instead
// of reading them again, each in a contained child of its own (a fork per
// read was most of what opening a small file cost).
//
// Never stale: strings are given only to reads through that very open
// (HDF5's serial number of an open file, never reused in a process), made
// while nothing else in the process had the file open (HDF5 would share that
// other open's state, perhaps older than what the probe read, with this one),
// and while the file is the one the probe read: device, inode, size and the
// modification and change times of the open file as they were before the
// probe (a file rewritten within the file system's timestamp granularity and
// at the same size is beyond what this can see, and beyond what the probe
// itself protects against).
//
// Bounded: one file's strings are kept, dropped when the next file is
// probed, whatever closes the file (H5Handle, H5Fclose of a released handle,
// or HDF5 keeping a file open while its objects are): kpe's readers read a
// file's strings right after opening it. The probe keeps at most an eighth
// of its memory limit of them, and a read takes its strings out (moved, not
// copied), so what stays is what nobody read.
//
// The caller holds the HDF5 lock, which guards what is kept.
#pragma once

#include <hdf5.h>
#include <sys/stat.h>

#include <compare>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace kpe {

// What the probe read: a dataset's values or an attribute's, the object
// named by the address of its header in the file.
struct ProbedItem {
  haddr_t object = HADDR_UNDEF;
  std::optional<std::string> attribute;  // nullopt: the dataset's own values
  auto operator<=>(const ProbedItem&) const = default;
};
using ProbedStrings = std::map<ProbedItem, std::vector<std::string>>;

// Drops what is kept: another file is about to be probed.
void forget_probed_strings();

// Keeps `strings`, which the probe read from the file that `file` has just
// opened read-only; `before`: the file's status taken before the probe.
// Keeps nothing when the file changed since or is open elsewhere in the
// process.
void keep_probed_strings(hid_t file, const struct stat& before, ProbedStrings strings);

// The `count` strings kept for `attribute` of `object` (nullopt: the dataset
// `object` itself), handed over; nullopt when none are kept for it.
std::optional<std::vector<std::string>> take_probed_strings(hid_t object, const std::optional<std::string>& attribute,
                                                            size_t count);

}  // namespace kpe
