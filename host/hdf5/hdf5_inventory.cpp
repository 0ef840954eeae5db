#include "host/hdf5/hdf5_inventory.h"

#include <sys/stat.h>

namespace kpe {
namespace {

bool same_state(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino && a.st_size == b.st_size &&
         a.st_mtim.tv_sec == b.st_mtim.tv_sec && a.st_mtim.tv_nsec == b.st_mtim.tv_nsec &&
         a.st_ctim.tv_sec == b.st_ctim.tv_sec && a.st_ctim.tv_nsec == b.st_ctim.tv_nsec;
}

}  // namespace

void Hdf5Inventory::bind(hid_t file, const struct stat& before) {
  bound_ = false;
  if (strings.empty()) return;
  H5O_info_t info;
  void* handle = nullptr;
  struct stat now;
  // The open counts itself; anything more is another open of the same file.
  const bool safe = H5Fget_obj_count(file, H5F_OBJ_ALL) == 1 && H5Oget_info2(file, &info, H5O_INFO_BASIC) >= 0 &&
                    H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 &&
                    ::fstat(*static_cast<int*>(handle), &now) == 0 && same_state(before, now);
  H5Eclear2(H5E_DEFAULT);
  if (!safe) {
    strings.clear();
    return;
  }
  bound_ = true;
  fileno_ = info.fileno;
  fd_ = *static_cast<int*>(handle);
  before_ = before;
}

std::optional<std::vector<std::string>> Hdf5Inventory::take_strings(hid_t object,
                                                                    const std::optional<std::string>& attribute,
                                                                    size_t count) {
  if (!bound_ || strings.empty()) return std::nullopt;
  H5O_info_t info;
  if (H5Oget_info2(object, &info, H5O_INFO_BASIC) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return std::nullopt;
  }
  // The object lives in the bound open, so its descriptor is still open.
  if (info.fileno != fileno_) return std::nullopt;
  const auto it = strings.find({info.addr, attribute});
  if (it == strings.end() || it->second.size() != count) return std::nullopt;
  struct stat now;
  if (::fstat(fd_, &now) != 0 || !same_state(before_, now)) {
    strings.clear();
    return std::nullopt;
  }
  std::vector<std::string> values = std::move(it->second);
  strings.erase(it);
  return values;
}

}  // namespace kpe
