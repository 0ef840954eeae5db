// Opening an untrusted HDF5 input: every HDF5 file kpe reads comes through
// open_hdf5_file, which probes it in a contained child first
// (metadata_probe.h) and hands back, beside the open file, what the probe
// found (hdf5_inventory.h) for the string readers of h5.h to take.
#pragma once

#include <string>

#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_inventory.h"

namespace kpe {

// An input file opened read-only right after its probe, with the probe's
// inventory bound to that open.
struct Hdf5Input {
  H5Handle file;
  Hdf5Inventory inventory;
};

// Refuses what is not a regular file (a FIFO would block the library
// forever), then lets probe_hdf5_metadata() read the metadata in a child
// process, so that a file that crashes or hangs libhdf5, or that stores data
// outside itself, is refused before it is parsed in-process; then opens it
// read-only. Errors (InputError) say whether the path is missing, a folder or
// another non-regular file, unreadable, not HDF5, damaged, or HDF5 that
// cannot be opened (truncated or damaged). Without `keep_strings` the
// inventory holds no strings: for a reader of slices, which whole strings
// would only burden (a /names of millions). The caller holds the HDF5 lock.
Hdf5Input open_hdf5_file(const std::string& path, bool keep_strings = true);

}  // namespace kpe
