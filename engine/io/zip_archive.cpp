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

int64_t ZipArchive::index_of(std::string_view name) const {
  const std::string member(name);
  const zip_int64_t index = zip_name_locate(archive_, member.c_str(), ZIP_FL_ENC_GUESS);
  if (index < 0) throw InputError(where(name) + ": no such member");
  return index;
}

uint64_t ZipArchive::member_size(std::string_view name) const {
  zip_stat_t stat;
  if (zip_stat_index(archive_, static_cast<zip_uint64_t>(index_of(name)), 0, &stat) != 0 ||
      !(stat.valid & ZIP_STAT_SIZE))
    throw InputError(where(name) + ": cannot read its size: " + zip_strerror(archive_));
  return stat.size;
}

namespace {

// A member inflated as it is read, never past its stated size.
class ZipMemberReader : public ByteReader {
 public:
  ZipMemberReader(zip_file_t* file, uint64_t size, std::string name) : file_(file), size_(size), name_(std::move(name)) {}
  ~ZipMemberReader() override { zip_fclose(file_); }

  size_t read(std::span<std::byte> out) override {
    size_t got = 0;
    while (got < out.size() && done_ < size_) {
      const uint64_t want = std::min<uint64_t>(out.size() - got, size_ - done_);
      const zip_int64_t n = zip_fread(file_, out.data() + got, want);
      if (n < 0) throw corrupt();
      if (n == 0)
        throw InputError(name_ + ": ends after " + std::to_string(done_) + " of " + std::to_string(size_) + " bytes");
      got += static_cast<size_t>(n);
      done_ += static_cast<uint64_t>(n);
    }
    if (done_ == size_ && !checked_end_) check_end();
    return got;
  }
  uint64_t size() const override { return size_; }
  const std::string& name() const override { return name_; }

 private:
  InputError corrupt() const { return InputError(name_ + ": corrupt data: " + zip_file_strerror(file_)); }
  // libzip checks the CRC when a read reaches the end of the member, which
  // the reads above need not have done: one more read must find the end.
  void check_end() {
    checked_end_ = true;
    std::byte past_end{};
    const zip_int64_t extra = zip_fread(file_, &past_end, 1);
    if (extra < 0) throw corrupt();
    if (extra > 0) throw InputError(name_ + ": more data than its stated size");
  }

  zip_file_t* file_;
  uint64_t size_;
  uint64_t done_ = 0;
  bool checked_end_ = false;
  std::string name_;
};

}  // namespace

std::unique_ptr<ByteReader> ZipArchive::open(std::string_view name, uint64_t max_bytes) const {
  const uint64_t size = member_size(name);
  if (size > max_bytes)
    throw InputError(where(name) + ": " + std::to_string(size) + " bytes, over the limit of " +
                     std::to_string(max_bytes));
  zip_file_t* file = zip_fopen_index(archive_, static_cast<zip_uint64_t>(index_of(name)), 0);
  if (!file) throw InputError(where(name) + ": cannot open: " + zip_strerror(archive_));
  return std::make_unique<ZipMemberReader>(file, size, where(name));
}

std::vector<uint8_t> ZipArchive::read(std::string_view name, uint64_t max_bytes) const {
  const std::unique_ptr<ByteReader> member = open(name, max_bytes);
  std::vector<uint8_t> bytes(member->size());
  member->read({reinterpret_cast<std::byte*>(bytes.data()), bytes.size()});
  return bytes;
}

}  // namespace kpe
