#include "host/hdf5/atomic_output.h"

#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <atomic>

#include "engine/base/error.h"
#include "host/hdf5/temp_output_name.h"

namespace kpe {
namespace fs = std::filesystem;
namespace {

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

// Best effort: a leftover that cannot be removed is left to a later run.
void remove_dead_leftovers(const fs::path& final) {
  const std::string name = final.filename().string();
  std::error_code ec;
  for (fs::directory_iterator it(folder_of(final), ec), end; !ec && it != end; it.increment(ec)) {
    const std::optional<OutputOwner> owner = temp_output_owner(it->path().filename().string(), name);
    std::error_code ignored;
    if (owner && !is_running(*owner)) fs::remove(it->path(), ignored);
  }
}

[[noreturn]] void throw_exists(const std::string& path) {
  throw OutputError(path + ": output exists (use --force to overwrite)");
}

}  // namespace

std::string partial_path(const std::string& final_path) { return final_path + ".partial"; }

void check_partial_name(const std::string& final_path) {
  const fs::path final(final_path);
  const long longest = ::pathconf(folder_of(final).c_str(), _PC_NAME_MAX);
  const size_t bytes = fs::path(partial_path(final_path)).filename().string().size();
  if (longest > 0 && bytes > static_cast<size_t>(longest))
    throw OutputError(final_path + ": the name is too long for a resumable output: its partial file '" +
                      final.filename().string() + ".partial' would have " + std::to_string(bytes) +
                      " bytes, over the folder's " + std::to_string(longest) + " (shorten it, or import without --resume)");
}

void check_output_name(const std::string& final_path) {
  const fs::path final(final_path);
  const fs::path folder = folder_of(final);
  const std::string name = final.filename().string();
  const long name_max = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  const size_t longest_name = name_max > 0 ? static_cast<size_t>(name_max) : NAME_MAX;
  if (name.size() > longest_name)
    throw OutputError(final_path + ": the name is too long: '" + name.substr(0, 40) + "...' has " +
                      std::to_string(name.size()) + " bytes, over the " + std::to_string(longest_name) +
                      " its folder takes");
  // The temporary file's path is the longer one with the longest serial.
  const size_t temp = (folder / temp_output_name(name, this_process(), UINT64_MAX)).string().size();
  const size_t bytes = std::max(final_path.size(), temp);
  if (bytes >= PATH_MAX)
    throw OutputError(final_path.substr(0, 80) + "...: the path is too long: it" +
                      (temp > final_path.size() ? "s temporary file's path" : "") + " has " + std::to_string(bytes) +
                      " bytes, over the " + std::to_string(PATH_MAX - 1) + " the system takes");
}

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
  check_output_name(final_path_);
  std::error_code ec;
  if (fs::is_directory(final_path_, ec)) throw OutputError(final_path_ + ": is a folder");
  remove_dead_leftovers(final_path_);
  if (fs::exists(final_path_, ec) && !force_) throw_exists(final_path_);
  check_folder(final_path_);
  if (resumable_) {
    check_partial_name(final_path_);
    temp_path_ = partial_path(final_path_);
    return;
  }
  static std::atomic<uint64_t> serial{0};
  const fs::path final(final_path_);
  temp_path_ = (folder_of(final) / temp_output_name(final.filename().string(), this_process(), serial++)).string();
  live_.emplace(temp_path_);
}

AtomicOutput::~AtomicOutput() {
  if (committed_ || resumable_) return;
  std::error_code ec;
  fs::remove(temp_path_, ec);
}

void AtomicOutput::commit() {
  // Without force, RENAME_NOREPLACE keeps an output another process created
  // since the constructor's check; filesystems without it get the check.
  sync_to_disk(temp_path_, final_path_);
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
  committed_ = true;
  live_.reset();
  sync_to_disk(folder_of(final_path_).string(), final_path_);
}

void write_text_output(const std::string& path, const std::string& text, bool force) {
  AtomicOutput output(path, force);
  {
    std::ofstream out(output.temp_path(), std::ios::binary);
    out << text;
    out.close();
    if (!out) throw OutputError(path + ": cannot write");
  }
  output.commit();
}

}  // namespace kpe
