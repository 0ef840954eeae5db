#include "engine/io/whole_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>

#include "engine/base/error.h"
#include "engine/base/format_bytes.h"
#include "engine/io/regular_file.h"

namespace kpe {
namespace {

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// `bytes`: the stated size, or nullopt for a file that grew past the bound.
[[noreturn]] void too_large(const std::string& path, std::string_view what, std::optional<uint64_t> bytes,
                            uint64_t max_bytes) {
  throw InputError(path + ": " + (bytes ? "is " + format_bytes(*bytes) : std::string("grows as it is read")) +
                   "; a " + std::string(what) + " is at most " + format_bytes(max_bytes));
}

}  // namespace

std::string read_whole_file(const std::string& path, std::string_view what, uint64_t max_bytes) {
  check_stored_file(path);
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(path + ": not a regular file (it changed as it was opened)");
  const auto size = static_cast<uint64_t>(st.st_size);
  if (size > max_bytes) too_large(path, what, size, max_bytes);

  // Room for the stated size and one byte more, which tells a file that
  // grows (read on, up to max_bytes) from one that ends where it said.
  std::string bytes(size + 1, '\0');
  size_t filled = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kWholeFileReadSeconds);
  for (;;) {
    if (filled == bytes.size()) {
      if (bytes.size() > max_bytes) too_large(path, what, std::nullopt, max_bytes);
      bytes.resize(std::min<uint64_t>(max_bytes + 1, 2 * bytes.size()));
    }
    const ssize_t got = ::read(fd.get(), bytes.data() + filled, bytes.size() - filled);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK)
        throw InputError(path + ": blocks on read (not stored content), not a " + std::string(what));
      throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
    }
    filled += static_cast<size_t>(got);
    if (std::chrono::steady_clock::now() > deadline)
      throw InputError(path + ": reading it took over " + std::to_string(kWholeFileReadSeconds) + " s");
  }
  bytes.resize(filled);
  return bytes;
}

}  // namespace kpe
