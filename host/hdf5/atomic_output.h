// Output files appear whole or not at all: they are written under a
// temporary name in the destination folder and renamed into place when
// complete. A reader never sees a half-written file, and a failed run leaves
// nothing behind.
#pragma once

#include <string>

namespace kpe {

class AtomicOutput {
 public:
  // Checks, before anything is written, that the destination folder exists
  // and is writable and that `final_path` does not exist unless `force`
  // (error "PATH: output exists (use --force to overwrite)"). Picks the
  // temporary path ".NAME.tmp-PID-RANDOM" beside it; creates nothing.
  AtomicOutput(std::string final_path, bool force);
  // Removes the temporary file unless commit() succeeded.
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

  // Renames the (closed, complete) temporary file to the final path. Without
  // force an output that appeared meanwhile is not replaced.
  void commit();

 private:
  std::string final_path_;
  std::string temp_path_;
  bool force_;
  bool committed_ = false;
};

}  // namespace kpe
