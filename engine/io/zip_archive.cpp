#include "engine/io/zip_archive.h"

#include <zip.h>

#include <algorithm>
#include <memory>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

std::string libzip_message(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string message = zip_error_strerror(&error);
  zip_error_fini(&error);
  return message;
}

struct FileCloser {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};

}  // namespace

ZipArchive::ZipArchive(const std::filesystem::path& path) : path_(path) {
  int code = 0;
  archive_ = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
  if (!archive_) throw InputError(path_.string() + ": cannot open as zip: " + libzip_message(code));
  const zip_int64_t count = zip_get_num_entries(archive_, 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* name = zip_get_name(archive_, static_cast<zip_uint64_t>(i), ZIP_FL_ENC_GUESS);
    if (!name) {
      const std::string message = zip_strerror(archive_);
      zip_discard(archive_);
      throw InputError(path_.string() + ": member " + std::to_string(i) + ": " + message);
    }
    names_.emplace_back(name);
  }
}

ZipArchive::~ZipArchive() { zip_discard(archive_); }

bool ZipArchive::has_member(std::string_view name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

std::string ZipArchive::where(std::string_view member) const {
  return path_.string() + ": member " + shown_text(member);
}

std::vector<uint8_t> ZipArchive::read(std::string_view name, uint64_t max_bytes) const {
  const std::string member(name);
  const zip_int64_t index = zip_name_locate(archive_, member.c_str(), ZIP_FL_ENC_GUESS);
  if (index < 0) throw InputError(where(name) + ": no such member");
  zip_stat_t stat;
  if (zip_stat_index(archive_, static_cast<zip_uint64_t>(index), 0, &stat) != 0 ||
      !(stat.valid & ZIP_STAT_SIZE))
    throw InputError(where(name) + ": cannot read its size: " + zip_strerror(archive_));
  if (stat.size > max_bytes)
    throw InputError(where(name) + ": " + std::to_string(stat.size) + " bytes, over the limit of " +
                     std::to_string(max_bytes));
  std::unique_ptr<zip_file_t, FileCloser> file(zip_fopen_index(archive_, static_cast<zip_uint64_t>(index), 0));
  if (!file) throw InputError(where(name) + ": cannot open: " + zip_strerror(archive_));
  std::vector<uint8_t> bytes(stat.size);
  auto corrupt = [&] { return InputError(where(name) + ": corrupt data: " + zip_file_strerror(file.get())); };
  for (uint64_t done = 0; done < bytes.size();) {
    const zip_int64_t got = zip_fread(file.get(), bytes.data() + done, bytes.size() - done);
    if (got < 0) throw corrupt();
    if (got == 0)
      throw InputError(where(name) + ": ends after " + std::to_string(done) + " of " +
                       std::to_string(bytes.size()) + " bytes");
    done += static_cast<uint64_t>(got);
  }
  // libzip checks the CRC when a read reaches the end of the member, which
  // the reads above need not have done: one more read must find the end.
  uint8_t past_end = 0;
  const zip_int64_t extra = zip_fread(file.get(), &past_end, 1);
  if (extra < 0) throw corrupt();
  if (extra > 0) throw InputError(where(name) + ": more data than its stated size");
  return bytes;
}

}  // namespace kpe
