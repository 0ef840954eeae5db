// AtomicOutput's temporary files: names that fit any legal final name and
// say whose they are, owners told alive or dead (PID reuse and reboots
// included), leftovers of dead runs removed by the next run for the same
// output and nothing else removed, the registry a signal handler empties,
// and the synced rename.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "engine/base/error.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/live_temp_files.h"
#include "host/hdf5/temp_output_name.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;
using kpe::AtomicOutput;
using kpe::OutputOwner;
using kpe::temp_output_name;
using kpe::temp_output_owner;

// A process that has ended and been reaped: its PID names nobody now (or,
// were it reused, a process with another start time).
OutputOwner dead_process() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  OutputOwner owner = kpe::this_process();
  owner.pid = child;
  return owner;
}

bool exists(const std::string& path) { return std::filesystem::exists(path); }

TEST(TempOutputName, SaysWhatAndWhoseAndIsReadBack) {
  const OutputOwner self = kpe::this_process();
  EXPECT_EQ(self.pid, getpid());
  EXPECT_EQ(kpe::running_process(getpid()), self);
  EXPECT_GT(self.start_ticks, 0u);
  EXPECT_EQ(self.boot.size(), 8u);
  const std::string name = temp_output_name("kp.h5", self, 3);
  EXPECT_EQ(name, ".kp.h5.kpe-tmp-" + std::to_string(getpid()) + "-" + std::to_string(self.start_ticks) + "-" +
                      self.boot + "-3");
  EXPECT_EQ(temp_output_owner(name, "kp.h5"), self);
  // Another output's temporary file, near misses and plain files are not ours.
  EXPECT_FALSE(temp_output_owner(temp_output_name("kp.h5x", self, 3), "kp.h5"));
  EXPECT_FALSE(temp_output_owner(temp_output_name("kp.h5", self, 3), "kp.h"));
  EXPECT_FALSE(temp_output_owner(name + "-", "kp.h5"));
  EXPECT_FALSE(temp_output_owner(name + "x", "kp.h5"));
  EXPECT_FALSE(temp_output_owner(".kp.h5.kpe-tmp-1-2-3", "kp.h5"));
  EXPECT_FALSE(temp_output_owner(".kp.h5.kpe-tmp-1-2-xyz-3", "kp.h5"));
  EXPECT_FALSE(temp_output_owner("kp.h5", "kp.h5"));
  // The temporary file of an output whose name looks like one.
  const std::string tricky = "kp.h5.kpe-tmp-1-2-ab-3";
  EXPECT_FALSE(temp_output_owner(temp_output_name(tricky, self, 0), "kp.h5"));
  EXPECT_EQ(temp_output_owner(temp_output_name(tricky, self, 0), tricky), self);
}

// Every legal name (up to 255 bytes, multi-byte characters included) gets
// a temporary name that is legal too, and distinct long names get distinct
// ones.
TEST(TempOutputName, FitsForEveryLegalName) {
  OutputOwner worst{4194304, 18446744073709551615ull, "ffffffff"};
  for (size_t length = 1; length <= 255; ++length) {
    const std::string ascii(length, 'a');
    EXPECT_LE(temp_output_name(ascii, worst, UINT64_MAX).size(), 255u) << length;
    std::string accented;
    while (accented.size() + 2 <= length) accented += "\xc3\xa9";  // é
    if (accented.empty()) continue;
    const std::string temp = temp_output_name(accented, worst, UINT64_MAX);
    EXPECT_LE(temp.size(), 255u) << length;
    // Cut at a character boundary: the name part is whole é's.
    const std::string part = temp.substr(1, temp.find(".kpe-tmp-") - 1);
    const std::string chars = part.substr(0, part.find('~'));
    EXPECT_EQ(chars.size() % 2, 0u) << temp;
    EXPECT_EQ(temp_output_owner(temp, accented), worst);
  }
  const std::string a(244, 'a'), b = std::string(243, 'a') + "b";
  EXPECT_NE(temp_output_name(a, worst, 0), temp_output_name(b, worst, 0));
  EXPECT_FALSE(temp_output_owner(temp_output_name(a, worst, 0), b));
}

TEST(TempOutputName, OwnersAreAliveOnlyWhileTheyRun) {
  const OutputOwner self = kpe::this_process();
  EXPECT_TRUE(kpe::is_running(self));
  EXPECT_FALSE(kpe::is_running(dead_process()));
  OutputOwner reused = self;  // this PID, but another process's start time
  reused.start_ticks += 1;
  EXPECT_FALSE(kpe::is_running(reused));
  OutputOwner other_boot = self;  // this PID and start time, before a reboot
  other_boot.boot = self.boot == "00000000" ? "11111111" : "00000000";
  EXPECT_FALSE(kpe::is_running(other_boot));
  // Another running process, then the same one ended.
  const pid_t child = fork();
  if (child == 0) {
    pause();
    _exit(0);
  }
  const std::optional<OutputOwner> running = kpe::running_process(child);
  ASSERT_TRUE(running);
  EXPECT_EQ(running->pid, child);
  EXPECT_TRUE(kpe::is_running(*running));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_FALSE(kpe::is_running(*running));
  EXPECT_FALSE(kpe::running_process(child));
}

TEST(AtomicOutput, ALegal244CharacterNameIsWritten) {
  TempDir dir;
  const std::string path = dir.file(std::string(240, 'k') + ".txt");
  AtomicOutput output(path, false);
  EXPECT_LE(std::filesystem::path(output.temp_path()).filename().string().size(), 255u);
  write_text_file(output.temp_path(), "whole");
  output.commit();
  EXPECT_EQ(read_file_bytes(path), "whole");
  EXPECT_EQ(dir.entries().size(), 1u);
}

// A resumable output's partial name keeps the whole name (a later run must
// find it), so a name it would push past the folder's limit is refused
// before anything is written; one that fits is used as it is.
TEST(AtomicOutput, APartialNameTooLongIsRefusedUpFront) {
  TempDir dir;
  const std::string long_path = dir.file(std::string(245, 'p') + ".h5");
  try {
    AtomicOutput output(long_path, false, /*resumable=*/true);
    ADD_FAILURE() << "a 256-byte partial name was accepted";
  } catch (const kpe::OutputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("too long for a resumable output"), std::string::npos) << message;
    EXPECT_NE(message.find("would have 256 bytes, over the folder's 255"), std::string::npos) << message;
  }
  EXPECT_TRUE(dir.entries().empty());
  AtomicOutput fits(dir.file(std::string(244, 'p') + ".5"), false, /*resumable=*/true);
  EXPECT_EQ(std::filesystem::path(fits.temp_path()).filename().string(), std::string(244, 'p') + ".5.partial");
}

// The next output for the same path removes leftovers of dead runs, and
// keeps those of running ones and other outputs' files.
TEST(AtomicOutput, RemovesLeftoversOfDeadRunsOnly) {
  TempDir dir;
  const std::string dead = dir.file(temp_output_name("kp.h5", dead_process(), 0));
  const std::string reused = [&] {
    OutputOwner owner = kpe::this_process();
    owner.start_ticks += 1;
    return dir.file(temp_output_name("kp.h5", owner, 0));
  }();
  const std::string alive = dir.file(temp_output_name("kp.h5", kpe::this_process(), 1000));
  const std::string other = dir.file(temp_output_name("other.h5", dead_process(), 0));
  for (const std::string& p : {dead, reused, alive, other}) write_text_file(p, "leftover");
  {
    AtomicOutput output(dir.file("kp.h5"), false);
    EXPECT_FALSE(exists(dead));
    EXPECT_FALSE(exists(reused));
    EXPECT_TRUE(exists(alive));
    EXPECT_TRUE(exists(other));
    EXPECT_EQ(temp_output_owner(std::filesystem::path(output.temp_path()).filename().string(), "kp.h5"),
              kpe::this_process());
  }
  // Also when the output exists and the run will fail without --force.
  const std::string dead_again = dir.file(temp_output_name("kp.h5", dead_process(), 0));
  write_text_file(dead_again, "leftover");
  write_text_file(dir.file("kp.h5"), "keep me");
  EXPECT_THROW(AtomicOutput(dir.file("kp.h5"), false), kpe::OutputError);
  EXPECT_FALSE(exists(dead_again));
  EXPECT_EQ(read_file_bytes(dir.file("kp.h5")), "keep me");
}

TEST(AtomicOutput, CommitLeavesTheFileAloneAndAFailureNothing) {
  TempDir dir;
  {
    AtomicOutput output(dir.file("a.h5"), false);
    write_text_file(output.temp_path(), "a");
    output.commit();
    EXPECT_TRUE(output.committed());
  }
  {
    AtomicOutput output(dir.file("b.h5"), false);
    write_text_file(output.temp_path(), "b");
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.h5"});
  // A commit that cannot sync (the temporary file was never written) fails
  // with one line naming the output, and nothing appears under its name.
  AtomicOutput output(dir.file("c.h5"), false);
  expect_mentions(error_of([&] { output.commit(); }), {dir.file("c.h5"), "cannot sync"});
  EXPECT_FALSE(exists(dir.file("c.h5")));
}

TEST(LiveTempFiles, TheSignalHandlersCleanupRemovesRegisteredFilesOnly) {
  TempDir dir;
  const std::string a = dir.file("a"), b = dir.file("b"), c = dir.file("c");
  for (const std::string& p : {a, b, c}) write_text_file(p, "x");
  {
    kpe::LiveTempFile live_a(a);
    { kpe::LiveTempFile live_b(b); }  // registered, then no longer
    kpe::remove_live_temp_files();
  }
  EXPECT_FALSE(exists(a));
  EXPECT_TRUE(exists(b));
  EXPECT_TRUE(exists(c));
  // More files than slots, over and over: the table never fills up for
  // good, as every registration gives its slot back.
  for (int round = 0; round < 3; ++round) {
    std::vector<std::unique_ptr<kpe::LiveTempFile>> many;
    for (int i = 0; i < kpe::LiveTempFile::kMaxLiveTempFiles + 5; ++i)
      many.push_back(std::make_unique<kpe::LiveTempFile>(dir.file("f" + std::to_string(i))));
  }
  write_text_file(a, "x");
  kpe::LiveTempFile live_a(a);
  kpe::remove_live_temp_files();
  EXPECT_FALSE(exists(a));
}

}  // namespace
