// The temporary outputs this process is writing right now, kept where a
// signal handler can remove them: a run stopped by SIGINT, SIGTERM or SIGHUP
// leaves no hidden file behind. The handler cannot take locks or allocate,
// so the paths live in a fixed table of C strings.
#pragma once

#include <string>

namespace kpe {

// Registers `path` (made absolute) for the lifetime of the object. A path
// that does not fit the table (more than kMaxLiveTempFiles at once, or
// longer than PATH_MAX) is not registered: it is then cleaned up as a dead
// run's leftover by the next run for the same output (see AtomicOutput).
class LiveTempFile {
 public:
  static constexpr int kMaxLiveTempFiles = 64;

  explicit LiveTempFile(const std::string& path);
  ~LiveTempFile();
  LiveTempFile(const LiveTempFile&) = delete;
  LiveTempFile& operator=(const LiveTempFile&) = delete;

 private:
  int slot_ = -1;
};

// Unlinks every registered path. Async-signal-safe: only atomic loads and
// unlink(2).
void remove_live_temp_files() noexcept;

}  // namespace kpe
