#include "host/import/import_fingerprint.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "engine/base/error.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;

// A file by path, size and modification time: an edited file (even one of
// the same size) reads as another file.
std::string file_line(const fs::path& path) {
  if (path.empty()) return "none";
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec);
  std::ostringstream out;
  out << path.string();
  if (!fs::is_directory(path, ec))
    out << ", " << size << " bytes, modified "
        << std::chrono::duration_cast<std::chrono::nanoseconds>(mtime.time_since_epoch()).count() << " ns";
  return out.str();
}

template <class T>
std::string optional_line(const std::optional<T>& value) {
  if (!value) return "from the files";
  std::ostringstream out;
  out.precision(17);
  out << *value;
  return out.str();
}

}  // namespace

std::vector<std::string> import_fingerprint(const ImportRequest& request, std::span<const SourceFile> files) {
  const ImportOptions& o = request.options;
  std::vector<std::string> lines = {
      std::string("format ") + import_format_id(o.format),
      "skeleton " + (o.skeleton.empty() ? std::string("from the files") : o.skeleton),
      "map " + file_line(o.map_file),
      "body model " + file_line(o.body_model),
      "texts " + (request.texts.empty() ? std::string("beside each motion") : file_line(request.texts)),
      "fps " + optional_line(o.fps),
      "up axis " + (o.up_axis ? std::string(*o.up_axis == UpAxis::y ? "y" : "z") : "from the files"),
      "metres per unit " + optional_line(o.metres_per_unit),
      "mean " + file_line(o.mean),
      "std " + file_line(o.std),
      std::string("bad files ") + (request.strict ? "fail the import" : "skipped"),
  };
  for (const SourceFile& file : files) lines.push_back("source '" + file.name + "': " + file_line(file.path));
  return lines;
}

void check_same_import(const std::string& partial, std::span<const std::string> recorded,
                       std::span<const std::string> current) {
  const size_t n = std::max(recorded.size(), current.size());
  for (size_t i = 0; i < n; ++i) {
    const std::string was = i < recorded.size() ? recorded[i] : "no more sources";
    const std::string now = i < current.size() ? current[i] : "no more sources";
    if (was != now)
      throw InputError(partial + ": partial file of another import (it has " + was + ", this import " + now +
                       "); import the same sources with the same options, or use --force without --resume to start over");
  }
}

}  // namespace kpe
