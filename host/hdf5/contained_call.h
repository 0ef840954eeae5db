// Containment of libhdf5 for untrusted inputs. A damaged file can make the
// library crash, loop, or allocate without bound while it parses metadata or
// follows variable-length string references into the global heap, and kpe
// cannot fix the library. Such work runs in a forked child under memory and
// time limits and sends its results back through a pipe; a child that dies
// or overruns makes the file a "damaged HDF5 file" and the parent, which
// never did the dangerous part itself, carries on to a one-line error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace kpe {

// Limits of a contained child. The memory limit is on top of the address
// space the process already has (the child is a copy of it): large enough
// for the /names of tens of millions of sequences, far below what the
// runaway allocations of damaged files reach.
struct ContainmentLimits {
  double seconds = 10.0;
  size_t extra_bytes = size_t{1} << 30;
};

// How a contained body ends, when it does not simply return.
enum class ContainedExit : int { refused = 2, out_of_memory = 3 };

// In the child: writes all of `bytes` to the parent.
void send_to_parent(int out_fd, const void* bytes, size_t size);
// In the child: ends it. With `refused`, `message` becomes the parent's
// error "CONTEXT: MESSAGE".
[[noreturn]] void end_contained(int out_fd, ContainedExit code, const std::string& message = {});
// In the child, after an HDF5 call failed: ends it with out_of_memory when
// the failure was a refused allocation (the memory limit at work), else
// returns, leaving HDF5's error stack as it is.
void end_if_out_of_memory(int out_fd);

// Runs body(out_fd) in a forked child under `limits` and returns all the
// child sent. Throws InputError
//   "CONTEXT: damaged HDF5 file (the HDF5 library crashed reading WHAT: Segmentation fault)"
//   "CONTEXT: damaged HDF5 file (reading WHAT took over 10 s)"
//   "CONTEXT: damaged HDF5 file (reading WHAT needed over 1 GiB)"
//   "CONTEXT: MESSAGE" (the body refused)
// The caller holds the HDF5 lock, so no other thread is inside the library
// when the process forks; the child inherits the library's state whole.
std::string run_contained(const std::string& context, const std::string& what, const ContainmentLimits& limits,
                          const std::function<void(int out_fd)>& body);

// How many contained calls this process has started: tests count them to see
// which reads needed a child of their own.
uint64_t contained_calls_started();

}  // namespace kpe
