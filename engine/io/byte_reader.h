// Where the bytes of a file format come from, so that one parser reads a
// file on disk, a buffer in memory, or (later) a member of a zip archive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace kpe {

class ByteReader {
 public:
  virtual ~ByteReader() = default;
  // Copies up to out.size() next bytes into `out`; returns how many (fewer
  // only at the end).
  virtual size_t read(std::span<std::byte> out) = 0;
  // Total bytes of the source.
  virtual uint64_t size() const = 0;
  // What error messages call the source: a path, or a name given to a buffer.
  virtual const std::string& name() const = 0;
};

// A file on disk; InputError "PATH: cannot open (REASON)" when it cannot be read.
class FileByteReader : public ByteReader {
 public:
  explicit FileByteReader(std::string path);
  size_t read(std::span<std::byte> out) override;
  uint64_t size() const override { return size_; }
  const std::string& name() const override { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  uint64_t size_ = 0;
};

// Bytes in memory, not copied: `bytes` must outlive the reader.
class MemoryByteReader : public ByteReader {
 public:
  MemoryByteReader(std::span<const std::byte> bytes, std::string name);
  size_t read(std::span<std::byte> out) override;
  uint64_t size() const override { return bytes_.size(); }
  const std::string& name() const override { return name_; }

 private:
  std::span<const std::byte> bytes_;
  size_t position_ = 0;
  std::string name_;
};

}  // namespace kpe
