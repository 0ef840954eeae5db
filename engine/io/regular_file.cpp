#include "engine/io/regular_file.h"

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

}  // namespace kpe
