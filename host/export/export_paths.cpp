#include "host/export/export_paths.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace fs = std::filesystem;

namespace {

// Why `name` cannot be a path below the output folder, or "" when it can.
std::string name_problem(const std::string& name) {
  if (name.empty()) return "an empty name is no file name";
  if (name.front() == '/') return "an absolute name would leave the output folder";
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) return "a control character in a name makes no file name";
    if (c == '\\') return "a backslash in a name makes no portable file name";
  }
  size_t start = 0;
  while (start <= name.size()) {
    const size_t end = std::min(name.find('/', start), name.size());
    const std::string_view part(name.data() + start, end - start);
    if (part.empty()) return "an empty path component ('//' or a trailing '/')";
    if (part == "." || part == "..") return "a '" + std::string(part) + "' component would leave the output folder";
    start = end + 1;
  }
  return "";
}

}  // namespace

fs::path export_path(const std::string& corpus, const fs::path& dir, const std::string& name,
                     const std::string& extension) {
  if (const std::string problem = name_problem(name); !problem.empty())
    throw InputError(corpus + ": sequence " + shown_text(name) + ": " + problem);
  return dir / (name + extension);
}

void make_export_folders(const fs::path& dir, const fs::path& file) {
  fs::path at;
  const fs::path relative = file.parent_path().lexically_relative(dir);
  const auto check_or_make = [](const fs::path& folder) {
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(folder, ec);
    if (fs::is_symlink(status) && folder != folder.root_path())
      throw OutputError(one_line(folder.string()) + ": a symbolic link on the way to an output (refused: it "
                        "could lead outside the output folder)");
    if (fs::exists(status)) {
      if (!fs::is_directory(status)) throw OutputError(one_line(folder.string()) + ": exists and is not a folder");
      return;
    }
    if (!fs::create_directory(folder, ec) && ec)
      throw OutputError(one_line(folder.string()) + ": cannot create the folder (" + ec.message() + ")");
  };
  std::error_code ec;
  if (!fs::exists(dir) && !fs::create_directories(dir, ec) && ec)
    throw OutputError(one_line(dir.string()) + ": cannot create the output folder (" + ec.message() + ")");
  if (!fs::is_directory(dir)) throw OutputError(one_line(dir.string()) + ": exists and is not a folder");
  at = dir;
  for (const fs::path& part : relative) {
    if (part == ".") continue;
    at /= part;
    check_or_make(at);
  }
}

}  // namespace kpe
