#include "host/hdf5/resume_record_slots.h"

#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>

#include "engine/base/error.h"

namespace kpe {
namespace {

// magic, generation, payload bytes, CRC-32 of generation + length + payload.
constexpr char kMagic[8] = {'k', 'p', 'e', '-', 'r', 'e', 'c', '1'};
constexpr size_t kHeaderBytes = 8 + 8 + 4 + 4;

template <class T>
void put(std::string& out, T value) {
  for (size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((static_cast<uint64_t>(value) >> (8 * i)) & 0xff));
}

// Reads little-endian values from a byte range; `ok` turns false past its end.
struct Cursor {
  const std::string& bytes;
  size_t at = 0;
  bool ok = true;
  template <class T>
  T get() {
    if (bytes.size() - at < sizeof(T)) {
      ok = false;
      return T{};
    }
    uint64_t value = 0;
    for (size_t i = 0; i < sizeof(T); ++i) value |= uint64_t{static_cast<unsigned char>(bytes[at + i])} << (8 * i);
    at += sizeof(T);
    return static_cast<T>(value);
  }
};

uint32_t checksum(const std::string& bytes, size_t from, size_t size) {
  return static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + from), static_cast<uInt>(size)));
}

void write_all(int fd, const std::string& bytes, uint64_t offset, const std::string& context) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pwrite(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(context + ": cannot write the resume record (" + std::strerror(errno) + ")");
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) throw OutputError(context + ": cannot sync the resume record (" + std::strerror(errno) + ")");
}

}  // namespace

std::string encode_record_slot(const RecordSlot& slot) {
  std::string payload;
  put<int64_t>(payload, slot.done);
  put<uint64_t>(payload, slot.fingerprint_address);
  put<uint32_t>(payload, static_cast<uint32_t>(slot.datasets.size()));
  for (const RecordedDataset& d : slot.datasets) {
    put<uint16_t>(payload, static_cast<uint16_t>(d.name.size()));
    payload += d.name;
    put<uint64_t>(payload, d.count);
    put<uint64_t>(payload, d.address);
  }
  if (kHeaderBytes + payload.size() > kResumeSlotBytes)
    throw Error("a resume record of " + std::to_string(slot.datasets.size()) + " datasets does not fit its " +
                std::to_string(kResumeSlotBytes) + "-byte slot");
  std::string out(kMagic, sizeof kMagic);
  put<uint64_t>(out, slot.generation);
  put<uint32_t>(out, static_cast<uint32_t>(payload.size()));
  const std::string summed = out.substr(8) + payload;
  put<uint32_t>(out, checksum(summed, 0, summed.size()));
  out += payload;
  out.resize(kResumeSlotBytes, '\0');
  return out;
}

std::optional<RecordSlot> decode_record_slot(const std::string& bytes) {
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
  Cursor header{bytes, 8};
  RecordSlot slot;
  slot.generation = header.get<uint64_t>();
  const uint32_t payload_bytes = header.get<uint32_t>();
  const uint32_t sum = header.get<uint32_t>();
  if (payload_bytes > bytes.size() - kHeaderBytes) return std::nullopt;
  std::string summed = bytes.substr(8, 12) + bytes.substr(kHeaderBytes, payload_bytes);
  if (checksum(summed, 0, summed.size()) != sum) return std::nullopt;
  const std::string payload = bytes.substr(kHeaderBytes, payload_bytes);
  Cursor in{payload};
  slot.done = in.get<int64_t>();
  slot.fingerprint_address = in.get<uint64_t>();
  const uint32_t n = in.get<uint32_t>();
  for (uint32_t i = 0; in.ok && i < n; ++i) {
    const uint16_t length = in.get<uint16_t>();
    if (!in.ok || payload.size() - in.at < length) return std::nullopt;
    RecordedDataset d{payload.substr(in.at, length)};
    in.at += length;
    d.count = in.get<uint64_t>();
    d.address = in.get<uint64_t>();
    slot.datasets.push_back(std::move(d));
  }
  if (!in.ok || in.at != payload.size()) return std::nullopt;
  return slot;
}

RecordSlots read_record_slots(int fd, const std::string& context) {
  std::string block(kResumeUserBlockBytes, '\0');
  size_t got = 0;
  while (got < block.size()) {
    const ssize_t n = ::pread(fd, block.data() + got, block.size() - got, static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(context + ": cannot read the resume record (" + std::strerror(errno) + ")");
    if (n == 0) break;  // a shorter file: the rest reads as zeros
    got += static_cast<size_t>(n);
  }
  RecordSlots slots;
  slots.blank = block.find_first_not_of('\0') == std::string::npos;
  for (uint64_t i = 0; i < 2; ++i) {
    std::optional<RecordSlot> slot = decode_record_slot(block.substr(i * kResumeSlotBytes, kResumeSlotBytes));
    if (slot && (!slots.newest || slot->generation > slots.newest->generation)) slots.newest = std::move(slot);
  }
  return slots;
}

void write_record_slot(int fd, const RecordSlot& slot, const std::string& context) {
  write_all(fd, encode_record_slot(slot), (slot.generation % 2) * kResumeSlotBytes, context);
}

void clear_record_slots(int fd, const std::string& context) {
  write_all(fd, std::string(kResumeUserBlockBytes, '\0'), 0, context);
}

}  // namespace kpe
