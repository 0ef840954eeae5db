#include "host/hdf5/partial_file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "engine/base/error.h"
#include "host/hdf5/atomic_output.h"

namespace kpe {

std::string partial_lock_path(const std::string& final_path) {
  const std::filesystem::path final(final_path);
  return (final.parent_path() / ("." + final.filename().string() + ".lock")).string();
}

PartialFileLock::PartialFileLock(const std::string& final_path) : path_(partial_lock_path(final_path)) {
  // A holder removes the file before it lets go, so a lock taken on a file
  // that is no longer at the path is a stale one: try again on the new one.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0)
      throw OutputError(partial_path(final_path) + ": cannot create its lock file '" + path_ + "' (" +
                        std::strerror(errno) + ")");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK)
        throw OutputError(partial_path(final_path) + ": another import is writing it (the lock '" + path_ +
                          "' is held)");
      throw OutputError(partial_path(final_path) + ": cannot lock '" + path_ + "' (" + std::strerror(error) + ")");
    }
    struct stat held {}, named {};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      break;
    ::close(fd_);
  }
  live_.emplace(path_);
}

PartialFileLock::~PartialFileLock() {
  live_.reset();
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace kpe
