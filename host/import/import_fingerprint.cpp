#include "host/import/import_fingerprint.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "engine/base/error.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;

// "2026-12-20 15:12:14.123456789 UTC": a time a person can read (the file
// clock's own count is nanoseconds from 2174, negative for every file).
std::string utc_time(fs::file_time_type time) {
  const auto since_1970 = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::file_clock::to_sys(time).time_since_epoch());
  const auto seconds = std::chrono::floor<std::chrono::seconds>(since_1970);
  const std::time_t whole = seconds.count();
  std::tm utc{};
  gmtime_r(&whole, &utc);
  char text[64];
  const size_t n = std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &utc);
  std::snprintf(text + n, sizeof text - n, ".%09lld UTC", static_cast<long long>((since_1970 - seconds).count()));
  return text;
}

// A file by path, size and modification time: an edited file (even one of
// the same size) reads as another file.
std::string file_line(const fs::path& path) {
  if (path.empty()) return "none";
  std::error_code ec;
  if (!fs::exists(path, ec)) return path.string() + ", absent";
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec);
  std::ostringstream out;
  out << path.string();
  if (!fs::is_directory(path, ec)) out << ", " << size << " bytes, modified " << utc_time(mtime);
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

std::vector<std::string> import_fingerprint(const ImportRequest& request, std::span<const SourceFile> files,
                                            const CaptionSource& captions) {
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
      std::string("sequences ") + (request.check_plausibility ? "checked for plausibility" : "unchecked"),
  };
  for (const SourceFile& file : files) {
    lines.push_back("source '" + file.name + "': " + file_line(file.path));
    if (const std::optional<fs::path> caption = captions.caption_file(file.name, file.path))
      lines.push_back("captions of '" + file.name + "': " + file_line(*caption));
  }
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
