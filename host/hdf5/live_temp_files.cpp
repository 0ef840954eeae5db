#include "host/hdf5/live_temp_files.h"

#include <limits.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <mutex>

namespace kpe {
namespace {

// A slot's path is written only while it is not live, and read (by the
// handler) only while it is: `live` is the handover.
struct Slot {
  std::atomic<bool> live{false};
  bool claimed = false;  // guarded by claim_mutex
  char path[PATH_MAX];
};

static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler reads these");

Slot slots[LiveTempFile::kMaxLiveTempFiles];
std::mutex claim_mutex;

}  // namespace

LiveTempFile::LiveTempFile(const std::string& path) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  if (ec || absolute.size() >= PATH_MAX) return;
  std::lock_guard lock(claim_mutex);
  for (int s = 0; s < kMaxLiveTempFiles; ++s) {
    if (slots[s].claimed) continue;
    slots[s].claimed = true;
    std::memcpy(slots[s].path, absolute.c_str(), absolute.size() + 1);
    slots[s].live.store(true, std::memory_order_release);
    slot_ = s;
    return;
  }
}

LiveTempFile::~LiveTempFile() {
  if (slot_ < 0) return;
  slots[slot_].live.store(false, std::memory_order_release);
  std::lock_guard lock(claim_mutex);
  slots[slot_].claimed = false;
}

void remove_live_temp_files() noexcept {
  for (Slot& slot : slots)
    if (slot.live.load(std::memory_order_acquire)) ::unlink(slot.path);
}

}  // namespace kpe
