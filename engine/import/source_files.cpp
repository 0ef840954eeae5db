#include "engine/import/source_files.h"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "engine/base/error.h"
#include "engine/io/regular_file.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;

std::string name_without_extension(const fs::path& relative) {
  fs::path name = relative;
  name.replace_extension();
  return name.generic_string();
}

void walk_folder(const fs::path& root, std::span<const std::string> extensions, std::vector<SourceFile>& out) {
  std::error_code ec;
  std::vector<SourceFile> found;
  fs::recursive_directory_iterator it(root, fs::directory_options::none, ec), end;
  if (ec) throw InputError(root.string() + ": cannot read folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw InputError(it->path().string() + ": cannot read folder: " + ec.message());
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    const std::string ext = lower_extension(it->path());
    if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) continue;
    found.push_back({it->path(), name_without_extension(it->path().lexically_relative(root)), true});
  }
  if (ec) throw InputError(root.string() + ": cannot read folder: " + ec.message());
  // Directory iteration order is the file system's; names sort the same on every machine.
  std::sort(found.begin(), found.end(), [](const SourceFile& a, const SourceFile& b) { return a.name < b.name; });
  out.insert(out.end(), found.begin(), found.end());
}

}  // namespace

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::vector<SourceFile> list_source_files(std::span<const std::string> sources,
                                          std::span<const std::string> extensions) {
  std::vector<SourceFile> files;
  for (const std::string& source : sources) {
    const fs::path path(source);
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) throw InputError(source + ": no such file or folder");
    if (fs::is_directory(status)) {
      walk_folder(path, extensions, files);
    } else {
      check_stored_file(source);  // a /proc file would be read forever
      files.push_back({path, path.stem().string(), false});
    }
  }
  return files;
}

}  // namespace kpe
