// Output files appear whole or not at all: they are written under a
// temporary name in the destination folder (see temp_output_name.h) and
// renamed into place when complete, synced to disk before and after. A
// reader never sees a half-written file, even after a power cut, and a failed
// run leaves nothing behind: an error or a signal removes the temporary file
// (see live_temp_files.h), and the file of a run killed outright is removed
// by the next run for the same output. A resumable output is written at the
// visible PATH.partial instead, which outlives a failed run so that a later
// run can continue it.
#pragma once

#include <optional>
#include <string>

#include "host/hdf5/live_temp_files.h"

namespace kpe {

// Where a resumable output is written until it is complete: "PATH.partial".
std::string partial_path(const std::string& final_path);
// Throws OutputError "PATH: the name is too long for a resumable output ..."
// when NAME.partial would exceed the longest file name its folder takes:
// unlike a temporary name, a partial name cannot be shortened, since a later
// run must find it.
void check_partial_name(const std::string& final_path);

// Throws OutputError "PATH: the name is too long ..." when the output's
// name exceeds the longest file name its folder takes, or when the path or
// the path of its temporary file would exceed the longest path the system
// takes: checked before a run, such an output would otherwise fail only when
// the finished file is moved into place.
void check_output_name(const std::string& final_path);

// fsync of a file or folder; OutputError "CONTEXT: cannot sync ..." on failure.
void sync_to_disk(const std::string& path, const std::string& context);

class AtomicOutput {
 public:
  // Checks, before anything is written, that the destination folder exists
  // and is writable and that `final_path` does not exist unless `force`
  // (error "PATH: output exists (use --force to overwrite)"). Removes the
  // temporary files of dead runs for the same output, then picks the
  // temporary path beside it (temp_output_name), or partial_path() when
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
  // force an output that appeared meanwhile is not replaced. The file is
  // synced to disk first, and its folder after the rename, so that a power
  // cut leaves neither an empty or torn file under the final name nor a
  // finished file without its name.
  void commit();

 private:
  std::string final_path_;
  std::string temp_path_;
  bool force_;
  bool resumable_;
  bool committed_ = false;
  std::optional<LiveTempFile> live_;  // none for a resumable output: it is meant to outlive the run
};

// Writes `text` (any bytes) to `path` through an AtomicOutput: whole or not
// at all, never over an existing file unless `force`.
void write_text_output(const std::string& path, const std::string& text, bool force);

}  // namespace kpe
