#include "host/hdf5/variable_strings.h"

#include <algorithm>
#include <cstring>
#include <exception>

#include "host/hdf5/contained_call.h"

namespace kpe {

void append_uint64(std::string& message, uint64_t value) {
  message.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void append_string(std::string& message, std::string_view value) {
  append_uint64(message, value.size());
  message.append(value);
}

StringsRead append_variable_strings(int out_fd, hid_t mem_type, size_t count, const RawRead& read,
                                    size_t max_size, std::string& message) {
  // A damaged dataspace can claim 2^62 strings: resize refuses them.
  std::vector<char*> pointers;
  try {
    pointers.resize(count, nullptr);
  } catch (const std::exception&) {
    end_contained(out_fd, ContainedExit::out_of_memory);
  }
  const bool read_ok = read(mem_type, pointers.data()) >= 0;
  if (!read_ok) end_if_out_of_memory(out_fd);
  StringsRead result = read_ok ? StringsRead::appended : StringsRead::failed;
  if (read_ok) {
    size_t size = 0;
    for (const char* p : pointers) size += sizeof(uint64_t) + (p ? std::strlen(p) : 0);
    if (size > max_size || message.size() > max_size - size) {
      result = StringsRead::too_long;
    } else {
      // One buffer for all: the caller sends it in one write, not a system
      // call per string.
      try {
        message.reserve(message.size() + size);
      } catch (const std::exception&) {
        end_contained(out_fd, ContainedExit::out_of_memory);
      }
      for (const char* p : pointers) append_string(message, p ? p : "");
    }
  }
  // The metadata probe reads item after item in one child. What a failed
  // read leaves in `pointers` is not to be trusted.
  if (read_ok)
    for (char* p : pointers)
      if (p) H5free_memory(p);
  return result;
}

std::optional<uint64_t> uint64_at(std::string_view message, size_t& at) {
  uint64_t value;
  if (message.size() - at < sizeof value) return std::nullopt;
  std::memcpy(&value, message.data() + at, sizeof value);
  at += sizeof value;
  return value;
}

std::optional<std::string> string_at(std::string_view message, size_t& at) {
  const std::optional<uint64_t> length = uint64_at(message, at);
  if (!length || message.size() - at < *length) return std::nullopt;
  std::string value(message.substr(at, *length));
  at += *length;
  return value;
}

std::optional<std::vector<std::string>> strings_at(std::string_view message, size_t& at, size_t count) {
  std::vector<std::string> values;
  values.reserve(std::min(count, (message.size() - at) / sizeof(uint64_t)));
  for (size_t i = 0; i < count; ++i) {
    std::optional<std::string> value = string_at(message, at);
    if (!value) return std::nullopt;
    values.push_back(std::move(*value));
  }
  return values;
}

}  // namespace kpe
