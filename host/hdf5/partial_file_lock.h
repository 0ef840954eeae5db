// One writer per partial file. Two resumable imports of one output would
// otherwise each continue or replace PATH.partial under the other: one
// renamed the other's unfinished file into place and reported success.
// The lock is an exclusive flock(2) on a lock file of its own beside the
// output, ".NAME.lock" (2 bytes shorter than "NAME.partial", so it fits
// wherever the partial's name does): not on the partial itself, which HDF5
// locks with flock too (two descriptors of one process would conflict),
// which is replaced when an import starts over, and which is renamed at
// commit. It is held for the whole run, whatever the run does with the
// partial (continue it, replace it, remove it), and the lock file is
// removed when the run ends (a killed run leaves it; the next one takes it
// over, as a dead holder's flock is gone).
#pragma once

#include <optional>
#include <string>

#include "host/hdf5/live_temp_files.h"

namespace kpe {

// The lock file of `final_path`'s partial file.
std::string partial_lock_path(const std::string& final_path);

class PartialFileLock {
 public:
  // Takes the lock without waiting. OutputError
  //   "PATH.partial: another import is writing it (the lock '.NAME.lock' is held)"
  // when another run holds it, and one naming the lock file when it cannot
  // be created; then nothing was changed.
  explicit PartialFileLock(const std::string& final_path);
  // Removes the lock file, then releases the lock.
  ~PartialFileLock();
  PartialFileLock(const PartialFileLock&) = delete;
  PartialFileLock& operator=(const PartialFileLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
  std::optional<LiveTempFile> live_;  // a run ended by a signal removes it too
};

}  // namespace kpe
