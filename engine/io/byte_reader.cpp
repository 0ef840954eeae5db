#include "engine/io/byte_reader.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "engine/base/error.h"
#include "engine/io/regular_file.h"

namespace kpe {

FileByteReader::FileByteReader(std::string path) : path_(std::move(path)) {
  // Also not a /proc file: its size says 0 and its reads may block.
  check_stored_file(path_);
  std::error_code ec;
  in_.open(path_, std::ios::binary);
  if (!in_) throw InputError(path_ + ": cannot open (" + std::strerror(errno) + ")");
  size_ = std::filesystem::file_size(path_, ec);
  if (ec) throw InputError(path_ + ": cannot read its size (" + ec.message() + ")");
}

size_t FileByteReader::read(std::span<std::byte> out) {
  in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(out.size()));
  const auto got = static_cast<size_t>(in_.gcount());
  if (in_.bad()) throw InputError(path_ + ": read failed (" + std::strerror(errno) + ")");
  return got;
}

MemoryByteReader::MemoryByteReader(std::span<const std::byte> bytes, std::string name)
    : bytes_(bytes), name_(std::move(name)) {}

size_t MemoryByteReader::read(std::span<std::byte> out) {
  const size_t got = std::min(out.size(), bytes_.size() - position_);
  std::copy_n(bytes_.begin() + position_, got, out.begin());
  position_ += got;
  return got;
}

}  // namespace kpe
