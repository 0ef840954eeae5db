// Output files appear whole or not at all: they are written under a
// temporary name in the destination folder and renamed into place when
// complete. A reader never sees a half-written file, and a failed run leaves
// nothing behind. A resumable output is written at the visible PATH.partial
// instead, which outlives a failed run so that a later run can continue it.
#pragma once

#include <string>

namespace kpe {

// Where a resumable output is written until it is complete: "PATH.partial".
std::string partial_path(const std::string& final_path);

// fsync of a file or folder; OutputError "CONTEXT: cannot sync ..." on failure.
void sync_to_disk(const std::string& path, const std::string& context);

class AtomicOutput {
 public:
  // Checks, before anything is written, that the destination folder exists
  // and is writable and that `final_path` does not exist unless `force`
  // (error "PATH: output exists (use --force to overwrite)"). Picks the
  // temporary path ".NAME.tmp-PID-RANDOM" beside it, or partial_path() when
  // `resumable`; creates nothing. An empty path is refused at once.
  AtomicOutput(std::string final_path, bool force, bool resumable = false);
  // Removes the temporary file unless commit() succeeded or it is resumable.
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

  // Renames the (closed, complete) temporary file to the final path. Without
  // force an output that appeared meanwhile is not replaced. A resumable
  // output is synced to disk first, and its folder after the rename, so that
  // neither the work nor its name is lost to a power cut.
  void commit();

 private:
  std::string final_path_;
  std::string temp_path_;
  bool force_;
  bool resumable_;
  bool committed_ = false;
};

}  // namespace kpe
