// The first contained call on every untrusted HDF5 input (see
// contained_call.h): before a file is opened in-process, a child opens it
// and reads every piece of metadata a kpe command may touch. The probe also
// refuses storage that reads silently wrong: virtual datasets (a missing
// source file reads as zeros), external raw files (a short one is padded
// with zeros), links into other files (which the probe would not have
// seen), and contiguous datasets whose shape needs more than the file
// stores (a damaged dataspace would be read for minutes).
#pragma once

#include <string>

#include "host/hdf5/contained_call.h"
#include "host/hdf5/hdf5_inventory.h"

namespace kpe {

// Opens `path` in a contained child, visits every link, group and dataset,
// reads every attribute and every string or variable-length dataset whole,
// walks every chunk index, and checks dataset layouts. Returns what it found
// (hdf5_inventory.h): every link, every object with its layout and chunk
// count, and the variable-length strings it read, as far as they fit in an
// eighth of the memory limit, or none without `keep_strings` (for a reader
// that reads its strings in slices). Unbound: open_hdf5_file (hdf5_input.h)
// binds it to the open that follows.
// Throws InputError:
//   "PATH: damaged HDF5 file (the HDF5 library crashed reading its metadata: Segmentation fault)"
//   "PATH: damaged HDF5 file (reading its metadata took over 10 s)"
//   "PATH: damaged HDF5 file (reading its metadata needed over 1 GiB)"
//   "PATH: damaged HDF5 file (dataset '/x' needs 1.7 GiB for its shape but the file stores 392 bytes)"
//   "PATH: damaged HDF5 file (the attributes of group '/' cannot be listed)"
//   "PATH: dataset '/joints' is a virtual dataset; ..." (and external storage, external links)
// Errors HDF5 reports without crashing are left to the in-process open,
// whose messages name the item. The caller holds the HDF5 lock.
Hdf5Inventory probe_hdf5_metadata(const std::string& path, const ContainmentLimits& limits = {},
                                  bool keep_strings = true);

}  // namespace kpe
