#include "engine/io/regular_file.h"

#include <linux/magic.h>
#include <sys/statfs.h>

#include <filesystem>
#include <system_error>

#include "engine/base/error.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;

const char* kind_of(fs::file_type type) {
  switch (type) {
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    default: return "not a file";
  }
}

// File systems whose files are made as they are read: a size of 0 that says
// nothing of what a read gives, reads that block (/proc/kmsg, trace_pipe) or
// never end.
const char* generated_file_system(const std::string& path) {
  struct statfs fs {};
  if (::statfs(path.c_str(), &fs) != 0) return nullptr;  // opening it names the problem
  switch (static_cast<unsigned long>(fs.f_type)) {
    case PROC_SUPER_MAGIC: return "/proc";
    case SYSFS_MAGIC: return "/sys";
    case DEBUGFS_MAGIC: return "debugfs";
    case TRACEFS_MAGIC: return "tracefs";
    default: return nullptr;
  }
}

}  // namespace

void check_regular_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw InputError(path + ": no such file");
  if (ec) throw InputError(path + ": cannot read (" + ec.message() + ")");
  if (status.type() == fs::file_type::directory) throw InputError(path + ": is a folder, not a file");
  if (status.type() != fs::file_type::regular)
    throw InputError(path + ": not a regular file (" + kind_of(status.type()) + ")");
}

void check_stored_file(const std::string& path) {
  check_regular_file(path);
  if (const char* fs = generated_file_system(path))
    throw InputError(path + ": is a " + fs + " file (made as it is read, not stored)");
}

}  // namespace kpe
