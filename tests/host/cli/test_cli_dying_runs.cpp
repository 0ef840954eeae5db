// Runs that die, as a user sees them: SIGINT, SIGTERM and SIGHUP remove the
// temporary output and end the run by that signal (128+signal in a shell);
// a run killed outright leaves a file named for its output and its owner,
// which the next run for the same output removes, while a running owner's
// file is kept; too many threads, a full disk, too little memory and HDF5
// errors raised in worker threads are one line, exit 1, nothing left behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/kp_file.h"
#include "host/hdf5/temp_output_name.h"
#include "tests/support/cli_support.h"
#include "tests/support/peak_memory_support.h"

namespace kpe {
namespace {

using kpe_test::CliRun;
using kpe_test::TempDir;

int lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

std::string write_sample_corpus(const TempDir& dir, int64_t sequences, int gzip_level = 0) {
  const std::string path = dir.file("c.h5");
  write_corpus(path, corpus_data_of(synthetic_corpus({sequences, 60, 300, 5})), false, gzip_level);
  return path;
}

// The owner recorded in the folder's temporary file for `output`, if any.
std::optional<OutputOwner> temp_file_owner(const TempDir& dir, const std::string& output) {
  for (const std::string& name : dir.entries())
    if (std::optional<OutputOwner> owner = temp_output_owner(name, output)) return owner;
  return std::nullopt;
}

// A failed run: exit 1 (not a crash), one line on stderr naming `mentions`.
void expect_one_line_failure(const CliRun& run, std::initializer_list<std::string> mentions) {
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_EQ(lines(run.err), 1) << run.err;
  for (const std::string& m : mentions) EXPECT_NE(run.err.find(m), std::string::npos) << m << " not in " << run.err;
}

// Starts `kpe extract CORPUS -o DIR/kp.h5`, lets it run in short slices
// until its temporary output exists, then sends `signal_number` and returns
// how the process ended. The child runs only while this process sleeps, so
// however busy the machine, it cannot finish between two looks.
int extract_then_signal(const TempDir& dir, const std::string& corpus, int signal_number) {
  const std::string output = dir.file("kp.h5");
  const pid_t child = fork();
  if (child == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(KPE_BINARY, KPE_BINARY, "extract", corpus.c_str(), "-o", output.c_str(), "--device", "cpu",
          "--threads", "1", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  for (;;) {
    usleep(200);
    kill(child, SIGSTOP);
    EXPECT_EQ(waitpid(child, &status, WUNTRACED), child);
    if (!WIFSTOPPED(status)) {
      ADD_FAILURE() << "kpe ended before its temporary output was seen";
      return status;
    }
    if (const std::optional<OutputOwner> owner = temp_file_owner(dir, "kp.h5")) {
      EXPECT_EQ(owner->pid, child);
      kill(child, signal_number);
      kill(child, SIGCONT);
      EXPECT_EQ(waitpid(child, &status, 0), child);
      return status;
    }
    kill(child, SIGCONT);
  }
}

TEST(CliDyingRuns, ASignalRemovesTheTemporaryOutputAndEndsTheRunByIt) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 300);
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    const int status = extract_then_signal(dir, corpus, signal_number);
    ASSERT_TRUE(WIFSIGNALED(status)) << strsignal(signal_number) << ": status " << status;
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"}) << strsignal(signal_number);
  }
  // What a shell reports for such a run: 128 + the signal. The shell runs
  // it in slices as above (and keeps its own "Terminated" to itself).
  const std::string output = dir.file("kp.h5");
  const std::string script =
      "exec 2>/dev/null\n"
      "'" KPE_BINARY "' extract '" + corpus + "' -o '" + output + "' --device cpu --threads 1 --quiet >/dev/null & pid=$!\n"
      "kill -STOP $pid; looks=0\n"
      "until ls -a '" + dir.path().string() + "' | grep -q kpe-tmp; do\n"
      "  looks=$((looks + 1)); [ -e '" + output + "' ] || [ $looks -gt 20000 ] && exit\n"
      "  kill -CONT $pid; sleep 0.001; kill -STOP $pid\n"
      "done\n"
      "kill -TERM $pid; kill -CONT $pid; wait $pid; echo $?\n";
  FILE* shell = popen(script.c_str(), "r");
  ASSERT_TRUE(shell);
  char reported[16] = {};
  ASSERT_TRUE(std::fgets(reported, sizeof reported, shell)) << "kpe ended before its temporary output was seen";
  pclose(shell);
  EXPECT_EQ(std::atoi(reported), 128 + SIGTERM);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"});
}

TEST(CliDyingRuns, AKilledRunsLeftoverIsNamedAndRemovedByTheNextRun) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 300);
  const int status = extract_then_signal(dir, corpus, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  const std::optional<OutputOwner> owner = temp_file_owner(dir, "kp.h5");
  ASSERT_TRUE(owner) << "no leftover named for kp.h5";
  EXPECT_FALSE(is_running(*owner));
  EXPECT_FALSE(std::filesystem::exists(dir.file("kp.h5")));

  const CliRun next = kpe_test::run_kpe(dir, "extract " + corpus + " -o " + dir.file("kp.h5") + " --device cpu --quiet");
  ASSERT_EQ(next.status, 0) << next.err;
  std::vector<std::string> entries = dir.entries();
  std::sort(entries.begin(), entries.end());
  EXPECT_EQ(entries, (std::vector<std::string>{"c.h5", "kp.h5"}));
  EXPECT_EQ(KpReader::open(dir.file("kp.h5")).sequences(), 300);
}

// A leftover whose owner runs (this test process) may be a run in progress:
// the next run leaves it alone.
TEST(CliDyingRuns, ALeftoverOfARunningOwnerIsKept) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 4);
  const std::string alive = dir.file(temp_output_name("kp.h5", this_process(), 7));
  { std::ofstream(alive) << "another run's work"; }
  const CliRun run = kpe_test::run_kpe(dir, "extract " + corpus + " -o " + dir.file("kp.h5") + " --device cpu --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(kpe_test::slurp(alive), "another run's work");
}

// The temporary name of a long output name is cut to fit.
TEST(CliDyingRuns, ALegal244CharacterOutputNameIsWritten) {
  TempDir dir;
  const std::string name = std::string(241, 's') + ".h5";
  const CliRun run = kpe_test::run_kpe(dir, "sample --sequences 3 -o " + dir.file(name));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{name});
  EXPECT_EQ(CorpusReader::open(dir.file(name)).sequences(), 3);
}

TEST(CliDyingRuns, AbsurdThreadCountsAreOneLine) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 4), output = dir.file("kp.h5");
  expect_one_line_failure(kpe_test::run_kpe(dir, "extract " + corpus + " -o " + output + " --threads 100000"),
                          {"100000 threads", "at most 1024"});
  // Threads the system refuses: 1000 stacks of 8 MiB do not fit in 1 GiB.
  expect_one_line_failure(
      kpe_test::run_kpe(dir, "extract " + corpus + " -o " + output + " --device cpu --threads 1000",
                        "ulimit -s 8192 && ulimit -v 1048576"),
      {"extract " + corpus + " -o " + output + ": system error: cannot start thread ", " of 1000 "});
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"});
}

// More memory for batches than the process may have: the allocation fails
// and the line names the command's files. The corpus (one sequence of 50 M
// frames it does not store) is large enough for batches of the whole budget:
// --memory is a ceiling, so a small corpus would take only what it needs.
TEST(CliDyingRuns, OutOfMemoryIsOneLineNamingTheFiles) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5"), output = dir.file("kp.h5");
  kpe_test::write_unwritten_corpus(corpus, 50'000'000);
  expect_one_line_failure(
      kpe_test::run_kpe(dir, "extract " + corpus + " -o " + output + " --device cpu --memory 16384",
                        "ulimit -v 2097152"),
      {"extract " + corpus + " -o " + output, "out of memory"});
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"});
}

// A damaged gzip chunk of /joints fails in the extraction's read stage, a
// thread of its own: one line, no HDF5 trace.
TEST(CliDyingRuns, HdfErrorsInWorkerThreadsAreOneLine) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 60, 4);
  haddr_t address = 0;
  hsize_t size = 0;
  {
    Hdf5Lock lock;
    const H5Handle file = open_hdf5_file(corpus).file;
    const H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
    const H5Handle space(H5Dget_space(joints.get()));
    hsize_t offset[3];
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info(joints.get(), space.get(), 0, offset, &mask, &address, &size), 0);
  }
  ASSERT_GT(size, 64u);
  {
    std::fstream file(corpus, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(address + 8));
    const std::string garbage(32, '\x5a');
    file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  const CliRun run = kpe_test::run_kpe(dir, "extract " + corpus + " -o " + dir.file("kp.h5") + " --device cpu");
  expect_one_line_failure(run, {corpus, "/joints"});
  EXPECT_EQ(run.err.find("HDF5-DIAG"), std::string::npos) << run.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"});
}

// Unmounts on destruction; mounted() is false where mounting is not allowed.
class SmallTmpfs {
 public:
  SmallTmpfs(const std::string& path, const char* size) : path_(path) {
    std::filesystem::create_directory(path_);
    mounted_ = geteuid() == 0 && ::mount("tmpfs", path_.c_str(), "tmpfs", 0, size) == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount(path_.c_str());
  }
  bool mounted() const { return mounted_; }

 private:
  std::string path_;
  bool mounted_ = false;
};

// A full disk: one line naming the output, exit 1 (no crash at exit), and
// nothing left on the full filesystem.
TEST(CliDyingRuns, AFullDiskIsOneLine) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 300);
  const std::string full = dir.file("full");
  SmallTmpfs tmpfs(full, "size=2m");
  if (!tmpfs.mounted()) GTEST_SKIP() << "mounting a tmpfs needs root";
  const std::string output = full + "/kp.h5";
  for (const char* compression : {"none", "gzip"}) {
    expect_one_line_failure(
        kpe_test::run_kpe(dir, "extract " + corpus + " -o " + output + " --device cpu --compression " + compression +
                                   (std::string(compression) == "gzip" ? " --indicators" : "")),
        {output});
    EXPECT_TRUE(std::filesystem::is_empty(full)) << compression;
  }
}

}  // namespace
}  // namespace kpe
