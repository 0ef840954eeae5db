#include "host/hdf5/probed_strings.h"

#include <sys/stat.h>

namespace kpe {
namespace {

struct Kept {
  unsigned long fileno = 0;  // HDF5's serial number of the open file
  int fd = -1;               // the descriptor HDF5 reads it through
  struct stat before {};
  ProbedStrings strings;
};

Kept& kept() {
  static Kept k;
  return k;
}

bool same_state(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino && a.st_size == b.st_size &&
         a.st_mtim.tv_sec == b.st_mtim.tv_sec && a.st_mtim.tv_nsec == b.st_mtim.tv_nsec &&
         a.st_ctim.tv_sec == b.st_ctim.tv_sec && a.st_ctim.tv_nsec == b.st_ctim.tv_nsec;
}

}  // namespace

void forget_probed_strings() { kept() = {}; }

void keep_probed_strings(hid_t file, const struct stat& before, ProbedStrings strings) {
  forget_probed_strings();
  if (strings.empty()) return;
  H5O_info_t info;
  void* handle = nullptr;
  struct stat now;
  // The open counts itself; anything more is another open of the same file.
  const bool kept_safe = H5Fget_obj_count(file, H5F_OBJ_ALL) == 1 && H5Oget_info2(file, &info, H5O_INFO_BASIC) >= 0 &&
                         H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 &&
                         ::fstat(*static_cast<int*>(handle), &now) == 0 && same_state(before, now);
  H5Eclear2(H5E_DEFAULT);
  if (kept_safe) kept() = {info.fileno, *static_cast<int*>(handle), before, std::move(strings)};
}

std::optional<std::vector<std::string>> take_probed_strings(hid_t object, const std::optional<std::string>& attribute,
                                                            size_t count) {
  Kept& k = kept();
  if (k.strings.empty()) return std::nullopt;
  H5O_info_t info;
  if (H5Oget_info2(object, &info, H5O_INFO_BASIC) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return std::nullopt;
  }
  // The object lives in the kept open, so its descriptor is still open.
  if (info.fileno != k.fileno) return std::nullopt;
  const auto it = k.strings.find({info.addr, attribute});
  if (it == k.strings.end() || it->second.size() != count) return std::nullopt;
  struct stat now;
  if (::fstat(k.fd, &now) != 0 || !same_state(k.before, now)) {
    forget_probed_strings();
    return std::nullopt;
  }
  std::vector<std::string> values = std::move(it->second);
  k.strings.erase(it);
  return values;
}

}  // namespace kpe
