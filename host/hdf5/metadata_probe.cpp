#include "host/hdf5/metadata_probe.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <optional>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/format_bytes.h"
#include "host/hdf5/h5.h"

namespace kpe {
namespace {

// How the child ends: exit codes the parent understands, or a signal.
enum ProbeExit : int { kFine = 0, kRefused = 2, kOutOfMemory = 3 };

// What the child tells the parent when it refuses a layout: one line.
constexpr size_t kMessageMax = 1024;

// ---- In the child ----------------------------------------------------------

struct Walk {
  int message_fd;
  bool out_of_memory = false;
};

[[noreturn]] void child_exit(const Walk& walk, ProbeExit code, const std::string& message = {}) {
  if (!message.empty()) {
    const std::string line = message.substr(0, kMessageMax);
    [[maybe_unused]] const ssize_t written = ::write(walk.message_fd, line.data(), line.size());
  }
  ::_exit(code);
}

herr_t note_allocation_failure(unsigned, const H5E_error2_t* err, void* out) {
  if (err->min_num == H5E_CANTALLOC || err->min_num == H5E_NOSPACE) *static_cast<bool*>(out) = true;
  return 0;
}

// After a failed call: a failed allocation is the memory limit at work,
// anything else is left to the in-process open.
void after_failure(Walk& walk) {
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, note_allocation_failure, &walk.out_of_memory);
  H5Eclear2(H5E_DEFAULT);
  if (walk.out_of_memory) child_exit(walk, kOutOfMemory);
}

// Reads `points` values of `type` through `read` into memory of the
// matching native type, then frees what variable-length reads allocated.
template <class Read>
void read_whole(Walk& walk, hid_t type, hid_t space, hssize_t points, Read&& read) {
  if (points <= 0) return;
  const H5Handle mem_type(H5Tget_native_type(type, H5T_DIR_DEFAULT));
  if (!mem_type) return after_failure(walk);
  const size_t size = H5Tget_size(mem_type.get());
  std::vector<unsigned char> buffer;
  try {
    buffer.resize(static_cast<size_t>(points) * size);
  } catch (const std::bad_alloc&) {
    child_exit(walk, kOutOfMemory);
  } catch (const std::length_error&) {
    child_exit(walk, kOutOfMemory);
  }
  if (read(mem_type.get(), buffer.data()) < 0) return after_failure(walk);
  if (H5Tdetect_class(mem_type.get(), H5T_VLEN) > 0 || H5Tis_variable_str(mem_type.get()) > 0)
    H5Dvlen_reclaim(mem_type.get(), space, H5P_DEFAULT, buffer.data());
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
  read_whole(walk, type.get(), space.get(), H5Sget_simple_extent_npoints(space.get()),
             [&](hid_t mem, void* buffer) { return H5Aread(attribute.get(), mem, buffer); });
  return 0;
}

void check_dataset(Walk& walk, hid_t dataset, const std::string& item) {
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  if (!dcpl) return after_failure(walk);
  const H5D_layout_t layout = H5Pget_layout(dcpl.get());
  if (layout == H5D_VIRTUAL)
    child_exit(walk, kRefused, item + " is a virtual dataset; kpe reads only data stored in the file "
                               "itself (a missing source file would read as zeros): copy it into a "
                               "regular dataset, e.g. with h5py ds[...]");
  if (H5Pget_external_count(dcpl.get()) > 0)
    child_exit(walk, kRefused, item + " is stored in external raw files; kpe reads only data stored in "
                               "the file itself (a short external file would read as zeros): copy it "
                               "into a regular dataset, e.g. with h5py ds[...]");
  if (layout == H5D_CHUNKED) {
    hsize_t chunks = 0;
    if (H5Dget_num_chunks(dataset, H5S_ALL, &chunks) < 0) after_failure(walk);
  }
  const H5Handle type(H5Dget_type(dataset));
  const H5Handle space(H5Dget_space(dataset));
  if (!type || !space) return after_failure(walk);
  // Strings (/names, /texts) are what kpe reads whole; numbers are read
  // in-process through the chunk index walked above.
  if (H5Tget_class(type.get()) == H5T_STRING || H5Tdetect_class(type.get(), H5T_VLEN) > 0)
    read_whole(walk, type.get(), space.get(), H5Sget_simple_extent_npoints(space.get()),
               [&](hid_t mem, void* buffer) {
                 return H5Dread(dataset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
               });
}

herr_t visit_object(hid_t file, const char* name, const H5O_info_t* info, void* data) {
  Walk& walk = *static_cast<Walk*>(data);
  const H5Handle object(H5Oopen(file, name, H5P_DEFAULT));
  if (!object) {
    after_failure(walk);
    return 0;
  }
  const std::string item = std::string(info->type == H5O_TYPE_GROUP ? "group" : "dataset") + " '/" +
                           (std::strcmp(name, ".") == 0 ? "" : name) + "'";
  if (H5Aiterate2(object.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, read_attribute, &walk) < 0)
    after_failure(walk);
  if (info->type == H5O_TYPE_DATASET) check_dataset(walk, object.get(), item);
  return 0;
}

[[noreturn]] void run_child(const std::string& path, const ProbeLimits& limits, size_t address_space,
                            int message_fd) {
  // The forking thread's signal mask and handlers are not the child's.
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  signal(SIGALRM, SIG_DFL);
  signal(SIGXCPU, SIG_DFL);
  const rlim_t seconds = static_cast<rlim_t>(std::ceil(limits.seconds));
  const rlimit cpu{seconds, seconds + 1};
  setrlimit(RLIMIT_CPU, &cpu);
  const rlimit memory{address_space + limits.extra_bytes, address_space + limits.extra_bytes};
  setrlimit(RLIMIT_AS, &memory);
  alarm(static_cast<unsigned>(seconds) + 1);  // the parent kills first; this covers a parent gone

  Walk walk{message_fd};
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file) after_failure(walk);
  if (file && H5Ovisit2(file.get(), H5_INDEX_NAME, H5_ITER_INC, visit_object, &walk, H5O_INFO_BASIC) < 0)
    after_failure(walk);
  child_exit(walk, kFine);
}

// ---- In the parent ---------------------------------------------------------

// Bytes of address space this process has mapped now (VmSize).
size_t address_space_now() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0;
  statm >> pages;
  return pages * static_cast<size_t>(sysconf(_SC_PAGESIZE));
}

// Waits for `child` up to `seconds`, polling with a sleep that grows to 1 ms
// (the probe of a small file takes a few milliseconds, and the wait should
// not add more); kills it on overrun.
// Returns the wait status, or nullopt when it overran.
std::optional<int> wait_for(pid_t child, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  long sleep_ns = 50'000;
  while (true) {
    int status = 0;
    const pid_t done = ::waitpid(child, &status, WNOHANG);
    if (done == child) return status;
    if (done < 0 && errno != EINTR) return std::nullopt;
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(child, SIGKILL);
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      return std::nullopt;
    }
    const timespec pause{0, sleep_ns};
    nanosleep(&pause, nullptr);
    sleep_ns = std::min(sleep_ns * 2, 1'000'000L);
  }
}

std::string read_message(int fd) {
  std::string message;
  char chunk[256];
  ssize_t n;
  while ((n = ::read(fd, chunk, sizeof chunk)) > 0 && message.size() < kMessageMax) message.append(chunk, n);
  return message;
}

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", seconds);
  return text;
}

}  // namespace

void probe_hdf5_metadata(const std::string& path, const ProbeLimits& limits) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC | O_NONBLOCK) != 0)
    throw InputError(path + ": cannot check the HDF5 file (pipe: " + std::strerror(errno) + ")");
  const size_t address_space = address_space_now();
  std::fflush(nullptr);  // nothing buffered is written twice (the child never flushes; belt and braces)
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw InputError(path + ": cannot check the HDF5 file (fork: " + std::strerror(error) + ")");
  }
  if (child == 0) {
    ::close(pipe_fds[0]);
    run_child(path, limits, address_space, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  const std::optional<int> status = wait_for(child, limits.seconds);
  const std::string message = read_message(pipe_fds[0]);
  ::close(pipe_fds[0]);

  const std::string damaged = path + ": damaged HDF5 file (";
  if (!status) throw InputError(damaged + "reading its metadata took over " + seconds_text(limits.seconds) + ")");
  if (WIFSIGNALED(*status)) {
    const int signal = WTERMSIG(*status);
    if (signal == SIGXCPU || signal == SIGALRM)
      throw InputError(damaged + "reading its metadata took over " + seconds_text(limits.seconds) + ")");
    throw InputError(damaged + "the HDF5 library crashed reading its metadata: " + strsignal(signal) + ")");
  }
  switch (WEXITSTATUS(*status)) {
    case kFine: return;
    case kRefused: throw InputError(path + ": " + message);
    case kOutOfMemory:
      throw InputError(damaged + "reading its metadata needed over " + format_bytes(limits.extra_bytes) + ")");
    default:
      throw InputError(damaged + "the HDF5 library failed reading its metadata: exit status " +
                       std::to_string(WEXITSTATUS(*status)) + ")");
  }
}

}  // namespace kpe
