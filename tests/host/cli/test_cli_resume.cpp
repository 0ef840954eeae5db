// `kpe import --resume` under attack: two runs of one output at once, a
// kill at every write to the partial file, sources and captions edited
// between runs, a damaged partial file. Kills and stops come from
// kill_at_write.c, preloaded into kpe: they fall at a chosen write, not at
// a chosen time, so the tests are exact on any machine.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <optional>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/partial_file_lock.h"
#include "host/hdf5/resume_record_slots.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;
using kpe_test::CliRun;
using kpe_test::TempDir;

// Every run is bounded: a kpe spinning on a damaged file is killed
// (SIGXCPU) after a minute of CPU time instead of hanging the test.
constexpr const char* kCpuBound = "ulimit -t 60";

// Eight motion files with captions beside them, one file that is not a
// motion (a row of /import_errors), in a source folder. The motions are
// ramps of distinct values, not bodies: every import of them is --no-sanity.
struct Sources {
  TempDir dir;
  std::string src = dir.file("src"), out = dir.file("c.h5");

  Sources() {
    for (int i = 0; i < 8; ++i) {
      std::vector<float> v;
      for (int k = 0; k < 4 * 17 * 3; ++k) v.push_back(0.001f * static_cast<float>(k) + static_cast<float>(i));
      const std::string name = "m0" + std::to_string(i);
      kpe_test::write_file(dir.path() / "src" / (name + ".npy"), kpe_test::npy_bytes<float>({4, 17, 3}, v));
      kpe_test::write_file(dir.path() / "src" / (name + ".txt"), "a person walks, take " + std::to_string(i) + "\n");
    }
    kpe_test::write_file(dir.path() / "src" / "bad.npy", "not an array");
  }

  // A checkpoint after every window of 4 files: several in one small import.
  std::string resume_args() const {
    return "import " + src + " -o " + out + " --resume --checkpoint-files 1 --threads 1 --quiet --no-sanity";
  }
};

// The shell prefix that preloads kill_at_write.c with `settings`.
std::string preloaded(const std::string& settings) {
  return std::string(kCpuBound) + "; export LD_PRELOAD='" KPE_KILL_AT_WRITE_LIBRARY "' " + settings;
}

// Writes kpe makes to the partial file in a whole resumable import of `s`.
int64_t partial_writes(const Sources& s) {
  const std::string count = s.dir.file("writes.txt");
  const CliRun run = kpe_test::run_kpe(s.dir, s.resume_args(), preloaded("KPE_COUNT_WRITES_TO='" + count + "'"));
  EXPECT_EQ(run.status, 0) << run.err;
  fs::remove(s.out);
  std::ifstream in(count);
  int64_t writes = 0;
  in >> writes;
  fs::remove(count);
  return writes;
}

// What a corpus holds, with the import's own datasets.
struct Held {
  CorpusData corpus;
  std::vector<std::vector<std::string>> records;
  bool has_resume = false;
};

Held held(const std::string& path) {
  Held h{read_corpus(path), {}, false};
  Hdf5Lock lock;
  const H5Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  for (const char* name : {"import_errors/names", "import_errors/reasons", "import_notes", "texts_all"})
    h.records.push_back(has_link(f.get(), name) ? read_string_dataset(f.get(), name, path, nullptr) : std::vector<std::string>{});
  h.has_resume = has_link(f.get(), "resume");
  return h;
}

void expect_same(const Held& a, const Held& b) {
  EXPECT_EQ(a.corpus.names, b.corpus.names);
  EXPECT_EQ(a.corpus.offsets, b.corpus.offsets);
  EXPECT_EQ(a.corpus.joints, b.corpus.joints);
  EXPECT_EQ(a.corpus.texts, b.corpus.texts);
  EXPECT_EQ(a.corpus.sequence_fps, b.corpus.sequence_fps);
  EXPECT_EQ(a.corpus.skeleton, b.corpus.skeleton);
  EXPECT_EQ(a.records, b.records);
  EXPECT_FALSE(a.has_resume);
}

// The folder's entries but the lock file a killed run leaves (the next run
// takes it over and removes it).
std::vector<std::string> entries_but_lock(const Sources& s) {
  std::vector<std::string> entries = s.dir.entries();
  std::erase(entries, fs::path(partial_lock_path(s.out)).filename().string());
  std::sort(entries.begin(), entries.end());
  return entries;
}

// Exactly one line on stderr, holding each of `mentions`.
void expect_one_line(const CliRun& run, std::initializer_list<std::string> mentions) {
  EXPECT_NE(run.status, 0);
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  for (const std::string& m : mentions) EXPECT_NE(run.err.find(m), std::string::npos) << m << " not in " << run.err;
}

// A resumable import of `s` killed at its `write`-th write to the partial
// file, before it (or, `torn`, after half of it).
void import_killed_at(const Sources& s, int64_t write, bool torn = false) {
  const CliRun run = kpe_test::run_kpe(
      s.dir, s.resume_args(),
      preloaded("KPE_KILL_AT_WRITE=" + std::to_string(write) + " KPE_KILL_TEARS=" + (torn ? "1" : "0")));
  ASSERT_TRUE(run.status == -1 || run.status == 128 + SIGKILL) << "not killed at write " << write << ": " << run.err;
}

// The import killed before each of its writes to the partial file in turn
// (every step of every checkpoint, of the file's creation and of the
// commit), and again half way through each (a torn write), then resumed:
// the resumed run succeeds and gives the corpus of an uninterrupted import,
// with nothing left beside it.
TEST(CliResume, KilledAtEveryWriteResumesToTheUninterruptedCorpus) {
  Sources s;
  ASSERT_EQ(kpe_test::run_kpe(s.dir, "import " + s.src + " -o " + s.dir.file("whole.h5") + " --quiet --no-sanity").status, 0);
  const Held whole = held(s.dir.file("whole.h5"));
  ASSERT_EQ(whole.records[0].size(), 1u);  // bad.npy
  const int64_t writes = partial_writes(s);
  ASSERT_GT(writes, 20);
  std::vector<std::string> with_corpus = entries_but_lock(s);
  with_corpus.push_back("c.h5");
  std::sort(with_corpus.begin(), with_corpus.end());
  for (int64_t step = 0; step < 2 * writes; ++step) {
    const int64_t write = step % writes + 1;
    const bool torn = step >= writes;
    SCOPED_TRACE("killed at write " + std::to_string(write) + " of " + std::to_string(writes) + (torn ? ", torn" : ""));
    import_killed_at(s, write, torn);
    const CliRun resumed = kpe_test::run_kpe(s.dir, s.resume_args(), kCpuBound);
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    expect_same(held(s.out), whole);
    EXPECT_EQ(entries_but_lock(s), with_corpus) << "files left beside the corpus";
    EXPECT_FALSE(fs::exists(partial_lock_path(s.out)));
    fs::remove(s.out);
  }
}

// A second run while the first holds the partial file (stopped at a write
// after a checkpoint): one line saying so, nothing touched; the first then
// finishes the corpus, which holds no resume record.
TEST(CliResume, ASecondRunOfALiveImportIsRefused) {
  Sources s;
  ASSERT_EQ(kpe_test::run_kpe(s.dir, "import " + s.src + " -o " + s.dir.file("whole.h5") + " --quiet --no-sanity").status, 0);
  const int64_t writes = partial_writes(s);
  const pid_t first = fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    setenv("LD_PRELOAD", KPE_KILL_AT_WRITE_LIBRARY, 1);
    setenv("KPE_STOP_AT_WRITE", std::to_string(writes / 2).c_str(), 1);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl("/bin/sh", "sh", "-c", (std::string("exec '" KPE_BINARY "' ") + s.resume_args()).c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  ASSERT_EQ(waitpid(first, &status, WUNTRACED), first);
  ASSERT_TRUE(WIFSTOPPED(status)) << status;
  const std::string partial = partial_path(s.out);
  const std::string bytes = kpe_test::slurp(partial);
  const auto entries = s.dir.entries();
  for (const std::string& extra : {std::string(""), std::string(" --force")}) {
    SCOPED_TRACE(extra);
    expect_one_line(kpe_test::run_kpe(s.dir, s.resume_args() + extra, kCpuBound),
                    {partial + ": another import is writing it"});
    EXPECT_EQ(kpe_test::slurp(partial), bytes);
    EXPECT_EQ(s.dir.entries(), entries);
  }
  // Without --resume, --force would remove the live import's partial file.
  expect_one_line(kpe_test::run_kpe(s.dir, "import " + s.src + " -o " + s.out + " --force --quiet --no-sanity", kCpuBound),
                  {partial + ": another import is writing it"});
  EXPECT_EQ(kpe_test::slurp(partial), bytes);
  kill(first, SIGCONT);
  ASSERT_EQ(waitpid(first, &status, 0), first);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  expect_same(held(s.out), held(s.dir.file("whole.h5")));
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_FALSE(fs::exists(partial_lock_path(s.out)));
}

// The partial file replaced under a writer (as a second import without the
// lock did): its commit refuses to rename a file holding a resume record.
TEST(CliResume, CommitRefusesAFileHoldingAResumeRecord) {
  TempDir dir;
  const std::string out = dir.file("c.h5");
  const CorpusHeader header{"kp15", 15};
  std::vector<float> joints(2 * 15 * 3, 0.5f);
  CorpusWriter first = CorpusWriter::create_resumable(out, header, false, {"first"});
  first.append("a", joints);
  std::optional<CorpusWriter> second = CorpusWriter::create_resumable(out, header, false, {"second"});
  second->append("b", joints);
  second->checkpoint(1);
  kpe_test::expect_mentions(kpe_test::error_of([&] { first.commit(); }),
                            {out + ": not committed", partial_path(out), "still holds a resume record"});
  EXPECT_FALSE(fs::exists(out));
  second.reset();
  EXPECT_EQ(read_resume_record(out)->fingerprint, std::vector<std::string>{"second"});
}

// The partial file of a run killed after its second checkpoint.
void import_killed_after_a_checkpoint(const Sources& s) {
  import_killed_at(s, partial_writes(s) * 2 / 3);
  ASSERT_GT(read_resume_record(s.out)->done, 0);
}

// A caption file edited between runs makes another import, as an edited
// source does: one line naming the caption file, the partial file kept.
TEST(CliResume, ACaptionEditedBetweenRunsIsAnotherImport) {
  Sources s;
  import_killed_after_a_checkpoint(s);
  const std::string partial = partial_path(s.out), bytes = kpe_test::slurp(partial);
  const fs::path caption = fs::path(s.src) / "m01.txt";
  const auto mtime = fs::last_write_time(caption);
  kpe_test::write_file(caption, "a person runs, take 1\n");  // the same size
  fs::last_write_time(caption, mtime + std::chrono::seconds(1));
  const auto entries = entries_but_lock(s);
  expect_one_line(kpe_test::run_kpe(s.dir, s.resume_args(), kCpuBound),
                  {partial + ": partial file of another import", "captions of 'm01'", caption.string()});
  EXPECT_EQ(kpe_test::slurp(partial), bytes);
  EXPECT_EQ(entries_but_lock(s), entries);
}

// The mismatch names the times it compares as UTC dates, not as counts of
// the file clock (negative nanoseconds).
TEST(CliResume, AMismatchShowsTimesAsUtcDates) {
  Sources s;
  import_killed_after_a_checkpoint(s);
  const fs::path source = fs::path(s.src) / "m02.npy";
  fs::last_write_time(source, fs::last_write_time(source) + std::chrono::hours(24));
  const CliRun run = kpe_test::run_kpe(s.dir, s.resume_args(), kCpuBound);
  expect_one_line(run, {"source 'm02'", " UTC, this import "});
  EXPECT_EQ(run.err.find(" ns"), std::string::npos) << run.err;
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  EXPECT_NE(run.err.find("modified " + std::to_string(utc.tm_year + 1900) + "-"), std::string::npos) << run.err;
}

// A partial file whose /joints declares 1.4e17 frames (a damaged extent
// that HDF5 would cut chunk by chunk for ever): one line naming the file
// and the dataset, within the CPU bound, and the file kept as it was.
TEST(CliResume, APartialFileDeclaringHugeJointsFailsInOneLine) {
  Sources s;
  import_killed_after_a_checkpoint(s);
  const std::string partial = partial_path(s.out);
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    const H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
    const hsize_t dims[3] = {140'000'000'000'000'000ull, 17, 3};
    ASSERT_GE(H5Dset_extent(joints.get(), dims), 0);
  }
  const std::string bytes = kpe_test::slurp(partial);
  const auto entries = entries_but_lock(s);
  expect_one_line(kpe_test::run_kpe(s.dir, s.resume_args(), kCpuBound),
                  {partial + ": dataset '/joints' declares 140000000000000000 frames"});
  EXPECT_EQ(kpe_test::slurp(partial), bytes);
  EXPECT_EQ(entries_but_lock(s), entries);
}

// The two slots of the record: the newest whole one is the record, a torn
// one (its checksum wrong) leaves the other, and a file never checkpointed
// reads as blank.
TEST(ResumeRecordSlots, ATornSlotLeavesTheOtherOne) {
  TempDir dir;
  const std::string path = dir.file("slots");
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  EXPECT_TRUE(read_record_slots(fd, path).blank);
  const RecordSlot older{1, 4, 96, {{"joints", 20, 800}, {"names", 4, 1200}}};
  const RecordSlot newer{2, 8, 96, {{"joints", 40, 800}, {"names", 8, 1200}, {"texts", 8, 4000}}};
  write_record_slot(fd, older, path);
  write_record_slot(fd, newer, path);
  RecordSlots slots = read_record_slots(fd, path);
  ASSERT_TRUE(slots.newest);
  EXPECT_EQ(slots.newest->generation, 2u);
  EXPECT_EQ(slots.newest->done, 8);
  EXPECT_EQ(slots.newest->datasets, newer.datasets);
  // Generation 2 lives in slot 0: a byte of it changed, slot 1 is the record.
  ASSERT_EQ(::pwrite(fd, "\x7f", 1, 40), 1);
  slots = read_record_slots(fd, path);
  ASSERT_TRUE(slots.newest);
  EXPECT_EQ(slots.newest->generation, 1u);
  EXPECT_EQ(slots.newest->datasets, older.datasets);
  EXPECT_FALSE(slots.blank);
  clear_record_slots(fd, path);
  slots = read_record_slots(fd, path);
  EXPECT_FALSE(slots.newest);
  EXPECT_TRUE(slots.blank);
  ::close(fd);
}

}  // namespace
}  // namespace kpe
