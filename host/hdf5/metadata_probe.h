// Containment of libhdf5 for untrusted inputs. A damaged file can make the
// library crash, loop, or allocate without bound while it parses metadata
// (string attributes, heaps, B-trees), and kpe cannot fix the library. So
// before a file is opened in-process, a forked child opens it and reads
// every piece of metadata a kpe command may touch, under memory and time
// limits; a child that dies or overruns marks the file as damaged and the
// parent never parses it. The probe also refuses storage that reads
// silently wrong: virtual datasets (a missing source file reads as zeros)
// and external raw files (a short one is padded with zeros).
#pragma once

#include <string>

namespace kpe {

// Limits of the probe child. The memory limit is on top of the address
// space the process already has (the child is a copy of it): large enough
// for the /names of tens of millions of sequences, far below what the
// runaway allocations of damaged files reach.
struct ProbeLimits {
  double seconds = 10.0;
  size_t extra_bytes = size_t{1} << 30;
};

// Opens `path` in a child process, visits every group and dataset, reads
// every attribute and every string or variable-length dataset whole, walks
// every chunk index, and checks dataset layouts. Throws InputError:
//   "PATH: damaged HDF5 file (the HDF5 library crashed reading its metadata)"
//   "PATH: damaged HDF5 file (reading its metadata took over 10 s)"
//   "PATH: damaged HDF5 file (reading its metadata needed over 1 GiB)"
//   "PATH: dataset '/joints' is a virtual dataset; ..." (and external storage)
// Errors HDF5 reports without crashing are left to the in-process open,
// whose messages name the item. The caller holds the HDF5 lock, so no other
// thread is inside the library when the process forks.
void probe_hdf5_metadata(const std::string& path, const ProbeLimits& limits = {});

}  // namespace kpe
