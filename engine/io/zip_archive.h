// Read-only access to the members of a zip archive (a .npz is a zip of .npy
// members), on libzip. Every failure is a kpe::InputError naming the archive
// and, where there is one, the member.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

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

  // The uncompressed bytes of a stored or deflated member. Throws for a
  // missing member, one whose uncompressed size exceeds max_bytes (checked
  // before anything is allocated), and data that fails to inflate or whose
  // CRC differs.
  std::vector<uint8_t> read(std::string_view name, uint64_t max_bytes) const;

 private:
  std::string where(std::string_view member) const;

  std::filesystem::path path_;
  zip* archive_ = nullptr;
  std::vector<std::string> names_;
};

}  // namespace kpe
