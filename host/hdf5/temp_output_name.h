// The name an output has while it is written, beside its final name:
//
//   .NAME.kpe-tmp-PID-START-BOOT-SERIAL
//
// It says what the file is (kpe's unfinished NAME) and whose it is: the
// writing process's id, its start time (clock ticks since boot, field 22 of
// /proc/PID/stat) and the first 8 digits of the boot id, so that a PID reused
// by another process or after a reboot does not pass for the owner. A run
// killed outright (SIGKILL, the OOM killer, a power cut) leaves such a file;
// the next run for the same output finds it by name and removes it once its
// owner is dead. NAME longer than kMaxNamePart bytes is cut (at a UTF-8
// character boundary) and followed by "~" and a hash of the whole name, so
// that the temporary name fits the 255-byte limit for any legal final name.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace kpe {

struct OutputOwner {
  int64_t pid = 0;
  uint64_t start_ticks = 0;
  std::string boot;  // 8 hex digits, "0" where /proc does not say

  bool operator==(const OutputOwner&) const = default;
};

// The running process (read afresh: a forked child is its own owner).
OutputOwner this_process();

// Process `pid` as it runs now; nullopt when there is none.
std::optional<OutputOwner> running_process(int64_t pid);

// Whether `owner` is a process running now (the same process, not one that
// reuses its PID).
bool is_running(const OutputOwner& owner);

// The temporary file name (no folder) for the output named `final_name`.
// `serial` tells apart outputs one process writes to the same name.
std::string temp_output_name(const std::string& final_name, const OutputOwner& owner, uint64_t serial);

// The owner recorded in `entry_name` when it is a temporary file name of
// `final_name` (as temp_output_name makes them); nullopt for any other name.
std::optional<OutputOwner> temp_output_owner(const std::string& entry_name, const std::string& final_name);

}  // namespace kpe
