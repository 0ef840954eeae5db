// Read-only access to the members of a zip archive (a .npz is a zip of .npy
// members), on libzip. Every failure is a kpe::InputError naming the archive
// and, where there is one, the member.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/byte_reader.h"

struct zip;  // libzip's archive handle (zip_t)

namespace kpe {

class ZipArchive {
 public:
  // Opens and checks the archive's structure (central directory against the
  // local headers): a missing file, a truncated or corrupt zip throws here.
  explicit ZipArchive(const std::filesystem::path& path);
  ~ZipArchive();
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Member names in central-directory order.
  const std::vector<std::string>& member_names() const { return names_; }
  bool has_member(std::string_view name) const;

  // The uncompressed size a member's directory entry states (what a reader
  // of it holds at most: reads stop there). Throws for a missing member.
  uint64_t member_size(std::string_view name) const;

  // A stored or deflated member as a ByteReader that inflates as it is
  // read, so that a parser converts it piece by piece instead of holding
  // its bytes. Its size() is the stated uncompressed size; it throws here
  // for a missing member or one over max_bytes (checked before anything is
  // allocated), and from read() for data that fails to inflate, ends early,
  // runs past its stated size or whose CRC differs. Its name() is "ARCHIVE:
  // member 'NAME'". The archive must outlive it.
  std::unique_ptr<ByteReader> open(std::string_view name, uint64_t max_bytes) const;

  // The whole member (through open).
  std::vector<uint8_t> read(std::string_view name, uint64_t max_bytes) const;

 private:
  std::string where(std::string_view member) const;
  int64_t index_of(std::string_view name) const;

  std::filesystem::path path_;
  zip* archive_ = nullptr;
  std::vector<std::string> names_;
};

}  // namespace kpe
