#include "host/hdf5/atomic_output.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "engine/base/error.h"

namespace kpe {
namespace fs = std::filesystem;
namespace {

std::string random_hex(int digits) {
  std::random_device device;
  std::uniform_int_distribution<int> digit(0, 15);
  std::string out;
  for (int i = 0; i < digits; ++i) out += "0123456789abcdef"[digit(device)];
  return out;
}

fs::path folder_of(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

void check_folder(const std::string& path) {
  const fs::path folder = folder_of(path);
  std::error_code ec;
  if (!fs::exists(folder, ec))
    throw OutputError(path + ": folder '" + folder.string() + "' does not exist");
  if (!fs::is_directory(folder, ec))
    throw OutputError(path + ": '" + folder.string() + "' is not a folder");
  if (access(folder.c_str(), W_OK | X_OK) != 0)
    throw OutputError(path + ": cannot write in folder '" + folder.string() + "' (" +
                      std::strerror(errno) + ")");
}

[[noreturn]] void throw_exists(const std::string& path) {
  throw OutputError(path + ": output exists (use --force to overwrite)");
}

}  // namespace

std::string partial_path(const std::string& final_path) { return final_path + ".partial"; }

// A read-only descriptor is enough for fsync.
void sync_to_disk(const std::string& path, const std::string& context) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int error = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) throw OutputError(context + ": cannot sync '" + path + "' to disk (" + std::strerror(error) + ")");
}

AtomicOutput::AtomicOutput(std::string final_path, bool force, bool resumable)
    : final_path_(std::move(final_path)), force_(force), resumable_(resumable) {
  if (final_path_.empty()) throw OutputError("the output path is empty");
  std::error_code ec;
  if (fs::is_directory(final_path_, ec)) throw OutputError(final_path_ + ": is a folder");
  if (fs::exists(final_path_, ec) && !force_) throw_exists(final_path_);
  check_folder(final_path_);
  if (resumable_) {
    temp_path_ = partial_path(final_path_);
    return;
  }
  const fs::path final(final_path_);
  std::string temp_name = ".";
  temp_name += final.filename().string();
  temp_name += ".tmp-" + std::to_string(getpid()) + "-" + random_hex(8);
  temp_path_ = (folder_of(final) / temp_name).string();
}

AtomicOutput::~AtomicOutput() {
  if (committed_ || resumable_) return;
  std::error_code ec;
  fs::remove(temp_path_, ec);
}

void AtomicOutput::commit() {
  // Without force, RENAME_NOREPLACE keeps an output another process created
  // since the constructor's check; filesystems without it get the check.
  if (resumable_) sync_to_disk(temp_path_, final_path_);
  int status;
  if (force_) {
    status = ::rename(temp_path_.c_str(), final_path_.c_str());
  } else {
    status = renameat2(AT_FDCWD, temp_path_.c_str(), AT_FDCWD, final_path_.c_str(),
                       RENAME_NOREPLACE);
    if (status != 0 && errno == EEXIST) throw_exists(final_path_);
    if (status != 0 && errno == EINVAL) {
      if (fs::exists(final_path_)) throw_exists(final_path_);
      status = ::rename(temp_path_.c_str(), final_path_.c_str());
    }
  }
  if (status != 0)
    throw OutputError(final_path_ + ": cannot move the finished output into place (" +
                      std::strerror(errno) + ")");
  if (resumable_) sync_to_disk(folder_of(final_path_).string(), final_path_);
  committed_ = true;
}

}  // namespace kpe
