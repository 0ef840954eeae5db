#include "host/hdf5/temp_output_name.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace kpe {
namespace {

// Long enough to recognise the name, short enough that the dot and the
// suffix (at most 80 bytes) still fit in 255 bytes.
constexpr size_t kMaxNamePart = 150;
constexpr const char* kMarker = ".kpe-tmp-";

std::string hex(uint64_t value, int digits) {
  std::string out(digits, '0');
  for (int i = digits - 1; i >= 0; --i, value >>= 4) out[i] = "0123456789abcdef"[value & 15];
  return out;
}

// FNV-1a: a stable hash of the whole name for names cut short.
uint64_t name_hash(const std::string& name) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string name_part(const std::string& final_name) {
  if (final_name.size() <= kMaxNamePart) return final_name;
  size_t cut = kMaxNamePart - 9;
  while (cut > 0 && (static_cast<unsigned char>(final_name[cut]) & 0xC0) == 0x80) --cut;
  return final_name.substr(0, cut) + "~" + hex(name_hash(final_name), 8);
}

bool all_of(const std::string& s, const char* alphabet) {
  return !s.empty() && s.find_first_not_of(alphabet) == std::string::npos;
}

template <typename T>
bool parse_decimal(const std::string& s, T& out) {
  if (!all_of(s, "0123456789")) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

// Field 22 of /proc/PID/stat (after the parenthesised command name, which
// may itself hold spaces and parentheses); nullopt when the process is gone
// or a zombie (field 3: dead, only waiting for its parent to reap it).
std::optional<uint64_t> start_ticks_of(int64_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  const std::string stat{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const size_t close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 1));
  std::string field;
  uint64_t ticks = 0;
  for (int f = 3; f <= 22 && fields >> field; ++f) {
    if (f == 3 && (field == "Z" || field == "X")) return std::nullopt;
    if (f == 22 && parse_decimal(field, ticks)) return ticks;
  }
  return std::nullopt;
}

const std::string& boot_id() {
  static const std::string id = [] {
    std::ifstream in("/proc/sys/kernel/random/boot_id");
    std::string text;
    in >> text;
    return text.size() >= 8 ? text.substr(0, 8) : std::string("0");
  }();
  return id;
}

}  // namespace

OutputOwner this_process() { return {getpid(), start_ticks_of(getpid()).value_or(0), boot_id()}; }

std::optional<OutputOwner> running_process(int64_t pid) {
  if (pid <= 0) return std::nullopt;
  const std::optional<uint64_t> start = start_ticks_of(pid);
  if (!start) return std::nullopt;
  return OutputOwner{pid, *start, boot_id()};
}

bool is_running(const OutputOwner& owner) {
  if (owner.boot != boot_id()) return false;
  if (const std::optional<OutputOwner> now = running_process(owner.pid)) return *now == owner;
  // No /proc entry: gone, unless /proc is not there at all.
  return this_process().start_ticks == 0 && owner.pid > 0 && (::kill(owner.pid, 0) == 0 || errno == EPERM);
}

std::string temp_output_name(const std::string& final_name, const OutputOwner& owner, uint64_t serial) {
  return "." + name_part(final_name) + kMarker + std::to_string(owner.pid) + "-" +
         std::to_string(owner.start_ticks) + "-" + owner.boot + "-" + std::to_string(serial);
}

std::optional<OutputOwner> temp_output_owner(const std::string& entry_name, const std::string& final_name) {
  const std::string prefix = "." + name_part(final_name) + kMarker;
  if (entry_name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  std::vector<std::string> fields{""};
  for (size_t i = prefix.size(); i < entry_name.size(); ++i)
    if (entry_name[i] == '-') fields.emplace_back();
    else fields.back() += entry_name[i];
  OutputOwner owner;
  uint64_t serial = 0;
  if (fields.size() != 4 || !parse_decimal(fields[0], owner.pid) ||
      !parse_decimal(fields[1], owner.start_ticks) || !all_of(fields[2], "0123456789abcdef") ||
      !parse_decimal(fields[3], serial))
    return std::nullopt;
  owner.boot = fields[2];
  return owner;
}

}  // namespace kpe
