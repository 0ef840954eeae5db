// Resumable imports (`kpe import --resume`): imports killed part way and
// continued give the corpus of an uninterrupted one; interrupted
// checkpoints fall back to the record; damaged partial files are contained
// and refused in one line; another import's partial file is kept.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/growing_dataset.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/resume_record_slots.h"
#include "host/import/import_run.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/host/import/import_run_support.h"
#include "tests/support/cli_support.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using namespace import_run_test;

// --- Resumable imports ---

// 40 kp17 arrays of 3 to 9 frames; every seventh has a NaN (a bad file), m005
// has one caption and m021 two, so /texts and /texts_all first appear in the
// middle of the walk.
struct ResumeSources {
  static constexpr int kFiles = 40;
  TempDir dir;
  ResumeSources() {
    for (int i = 0; i < kFiles; ++i) write_source(i, 3 + i % 7);
    write_file(dir.path() / "src" / "m005.txt", "a person waves\n");
    write_file(dir.path() / "src" / "m021.txt", "a person runs\nsomeone jogs\n");
  }
  void write_source(int i, int64_t frames) {
    std::vector<float> v = ramp(frames, 17, static_cast<float>(i));
    if (i % 7 == 6) v[5] = std::nanf("");
    char name[16];
    std::snprintf(name, sizeof name, "m%03d.npy", i);
    write_file(dir.path() / "src" / name, npy_bytes<float>({frames, 17, 3}, v));
  }
  ImportRequest request(const std::string& output) const {
    ImportRequest r = request_for({dir.file("src")}, dir.file(output));
    r.resume = true;
    r.checkpoint_files = 16;  // windows of 8 files (2 threads): a checkpoint every other window
    return r;
  }
};

void expect_same_corpus(const Written& got, const Written& want) {
  EXPECT_EQ(got.names, want.names);
  EXPECT_EQ(got.texts, want.texts);
  EXPECT_EQ(got.fps, want.fps);
  EXPECT_EQ(got.offsets, want.offsets);
  EXPECT_EQ(got.skeleton, want.skeleton);
  EXPECT_EQ(got.joints, want.joints);
  EXPECT_EQ(got.error_names, want.error_names);
  EXPECT_EQ(got.error_reasons, want.error_reasons);
  EXPECT_EQ(got.notes, want.notes);
  EXPECT_EQ(got.texts_all, want.texts_all);
}

// Runs `request` in a child process that SIGKILLs itself once `kill_at`
// files of the walk are read: no destructor, flush or cleanup runs.
void import_killed_after(ImportRequest request, int64_t kill_at) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    request.after_files = [kill_at](int64_t done) {
      if (done >= kill_at) raise(SIGKILL);
    };
    try {
      run_import(request);
    } catch (...) {
    }
    _exit(3);  // finished without being killed
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
}

TEST(ImportResume, KilledImportsResumeToTheUninterruptedCorpus) {
  ResumeSources src;
  ImportRequest plain = request_for({src.dir.file("src")}, src.dir.file("whole.h5"));
  run_import(plain);
  const Written whole = read_written(src.dir.file("whole.h5"));
  ASSERT_EQ(whole.texts_all.size(), whole.names.size());  // m021's two captions
  ASSERT_EQ(whole.error_names.size(), 5u);

  // Killed after the first window (before any checkpoint past the file's
  // creation), after a window following a checkpoint (its files lost), and
  // after the last window, before the commit.
  const std::vector<std::pair<int64_t, int64_t>> kill_at_and_done = {{8, 0}, {24, 16}, {40, 32}};
  for (const auto& [kill_at, done] : kill_at_and_done) {
    SCOPED_TRACE("killed after " + std::to_string(kill_at) + " files");
    const std::string out = "resumed" + std::to_string(kill_at) + ".h5";
    import_killed_after(src.request(out), kill_at);
    const std::string partial = partial_path(src.dir.file(out));
    ASSERT_TRUE(fs::exists(partial));
    EXPECT_FALSE(fs::exists(src.dir.file(out)));
    const std::optional<ResumeRecord> record = read_resume_record(src.dir.file(out));
    ASSERT_TRUE(record);
    EXPECT_EQ(record->done, done);
    if (done > 0) {
      // A readable corpus holding the good files among the first `done`.
      const CorpusReader reader = CorpusReader::open(partial);
      std::vector<std::string> want;
      for (const std::string& name : whole.names)
        if (std::stoi(name.substr(1)) < done) want.push_back(name);
      EXPECT_EQ(reader.names(), want);
    }
    const ImportSummary s = run_import(src.request(out));
    EXPECT_EQ(s.resumed_files, done);
    EXPECT_EQ(s.sequences, static_cast<int64_t>(whole.names.size()));
    EXPECT_EQ(s.failures.size(), whole.error_names.size());
    EXPECT_FALSE(fs::exists(partial));
    expect_same_corpus(read_written(src.dir.file(out)), whole);
  }
}

// What a checkpoint interrupted before its record leaves: tables longer
// than the record counts, a dataset it does not list, frames past the
// recorded sequences. The resumed import cuts them back and redoes the files.
TEST(ImportResume, AnInterruptedCheckpointFallsBackToTheRecord) {
  ResumeSources src;
  run_import(request_for({src.dir.file("src")}, src.dir.file("whole.h5")));
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_TRUE(file);
    const std::vector<std::string> names = read_string_dataset(file.get(), "names", partial, nullptr);
    std::vector<std::string> longer = names;
    longer.push_back("stray");
    grow_string_dataset(file.get(), "names", longer, names.size(), partial);
    // m005's caption is before the record, m021's two after it: /texts is
    // recorded, /texts_all is not.
    std::vector<std::string> texts = read_string_dataset(file.get(), "texts", partial, nullptr);
    texts.push_back("stray caption");
    grow_string_dataset(file.get(), "texts", texts, texts.size() - 1, partial);
    grow_string_dataset(file.get(), kTextsAll, texts, 0, partial);
    const H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
    const std::vector<hsize_t> shape = dataset_shape(joints.get());
    const hsize_t more[3] = {shape[0] + 5, shape[1], 3};
    ASSERT_GE(H5Dset_extent(joints.get(), more), 0);
  }
  EXPECT_EQ(read_resume_record(src.dir.file("c.h5"))->done, 16);
  const ImportSummary s = run_import(src.request("c.h5"));
  EXPECT_EQ(s.resumed_files, 16);
  expect_same_corpus(read_written(src.dir.file("c.h5")), read_written(src.dir.file("whole.h5")));
}

// Where a string of a partial file lies: the global heap object holding its
// bytes is (index u16, references u16, reserved u32, size u64, bytes) in a
// collection that starts with "GCOL", and a dataset refers to it as (length
// u32, collection address u64, index u32). The offset of the string's bytes
// (not one inside a longer string), and of the reference to them.
size_t heap_object_of(const std::string& bytes, const std::string& value) {
  for (size_t at = bytes.find(value); at != std::string::npos; at = bytes.find(value, at + 1)) {
    uint64_t size = 0;
    if (at >= 16) std::memcpy(&size, bytes.data() + at - 8, 8);
    if (size == value.size()) return at;
  }
  return std::string::npos;
}

size_t heap_reference_of(const std::string& bytes, const std::string& value) {
  const size_t at = heap_object_of(bytes, value);
  if (at == std::string::npos) return at;
  uint16_t index = 0;
  std::memcpy(&index, bytes.data() + at - 16, 2);
  // HDF5 addresses count from the superblock, after the partial file's user block.
  const uint64_t collection = bytes.rfind("GCOL", at) - kResumeUserBlockBytes;
  const uint32_t length = static_cast<uint32_t>(value.size()), index32 = index;
  char reference[16];
  std::memcpy(reference, &length, 4);
  std::memcpy(reference + 4, &collection, 8);
  std::memcpy(reference + 12, &index32, 4);
  return bytes.find(std::string(reference, 16));
}

// A heap index past its collection's objects: libhdf5 1.10 reads far outside
// the collection and crashes (see test_untrusted_hdf5.cpp).
void damage_heap_reference(const std::string& path, const std::string& value) {
  std::string bytes = kpe_test::read_file_bytes(path);
  const size_t reference = heap_reference_of(bytes, value);
  ASSERT_NE(reference, std::string::npos) << value;
  const uint32_t index = 0x7fffffff;
  std::memcpy(bytes.data() + reference + 12, &index, 4);
  write_file(path, bytes);
}

// The first byte of a string's heap object made one that is never UTF-8.
void damage_string_bytes(const std::string& path, const std::string& value) {
  std::string bytes = kpe_test::read_file_bytes(path);
  const size_t at = heap_object_of(bytes, value);
  ASSERT_NE(at, std::string::npos) << value;
  bytes[at] = '\xff';
  write_file(path, bytes);
}

// A resume reads the partial file in a contained child, copying what its
// record counts: a partial file whose heap would crash libhdf5 fails, the
// process lives on, and the file is kept as it was.
TEST(ImportResume, ReopeningADamagedPartialFileIsContained) {
  ResumeSources src;
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  damage_heap_reference(partial, "m001");
  const std::string damaged = kpe_test::read_file_bytes(partial);
  kpe_test::expect_mentions(
      kpe_test::error_of([&] { CorpusWriter::reopen_resumable(src.dir.file("c.h5"), false); }),
      {partial + ": damaged HDF5 file (the HDF5 library crashed reading dataset '/names'"});
  EXPECT_EQ(kpe_test::read_file_bytes(partial), damaged);
  EXPECT_FALSE(fs::exists(resumed_copy_path(src.dir.file("c.h5"))));
}

// `kpe import --resume` on a partial file damaged where a killed run cannot
// damage it but a disk can, its strings: one line naming the file and the
// problem, exit status 1, the folder as it was. The sound file resumes to
// the uninterrupted corpus.
TEST(ImportResume, ADamagedPartialFileFailsInOneLine) {
  ResumeSources src;
  run_import(request_for({src.dir.file("src")}, src.dir.file("whole.h5")));
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  const std::string sound = kpe_test::read_file_bytes(partial);
  const std::string resume =
      "import " + src.dir.file("src") + " -o " + src.dir.file("c.h5") + " --resume --quiet --no-sanity";
  const std::vector<std::pair<void (*)(const std::string&, const std::string&), std::string>> damages = {
      {damage_heap_reference, partial + ": damaged HDF5 file (the HDF5 library crashed reading"},
      {damage_string_bytes, partial + ": dataset '/names' entry 1 is not valid UTF-8"}};
  for (const auto& [damage, message] : damages) {
    SCOPED_TRACE(message);
    write_file(partial, sound);
    damage(partial, "m001");
    std::vector<std::string> before = src.dir.entries();
    // The killed run's lock file, which the next run takes over and removes.
    std::erase(before, ".c.h5.lock");
    const kpe_test::CliRun run = kpe_test::run_kpe(src.dir, resume);
    EXPECT_EQ(run.status, 1);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
    std::vector<std::string> after = src.dir.entries();
    std::sort(before.begin(), before.end());
    std::sort(after.begin(), after.end());
    EXPECT_EQ(after, before);
  }
  write_file(partial, sound);
  const kpe_test::CliRun run = kpe_test::run_kpe(src.dir, resume);
  ASSERT_EQ(run.status, 0) << run.err;
  expect_same_corpus(read_written(src.dir.file("c.h5")), read_written(src.dir.file("whole.h5")));
}

TEST(ImportResume, AnotherImportIsRefusedAndItsPartialFileKept) {
  ResumeSources src;
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  const std::string before = kpe_test::read_file_bytes(partial);
  src.write_source(3, 4);  // one more frame: another file
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(src.request("c.h5")); }),
                            {"c.h5.partial", "another import", "source 'm003'"});
  src.write_source(3, 3 + 3 % 7);
  ImportRequest other_rate = src.request("c.h5");
  other_rate.options.fps = 25.0;
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(other_rate); }),
                            {"c.h5.partial", "another import", "fps from the files", "fps 25"});
  EXPECT_EQ(kpe_test::read_file_bytes(partial), before);
  EXPECT_FALSE(fs::exists(src.dir.file("c.h5")));
}

TEST(ImportResume, NothingToResumeStartsAndCommitsAPartialFile) {
  ResumeSources src;
  run_import(request_for({src.dir.file("src")}, src.dir.file("whole.h5")));
  const ImportSummary s = run_import(src.request("c.h5"));
  EXPECT_EQ(s.resumed_files, 0);
  EXPECT_FALSE(fs::exists(partial_path(src.dir.file("c.h5"))));
  expect_same_corpus(read_written(src.dir.file("c.h5")), read_written(src.dir.file("whole.h5")));
}

TEST(ImportResume, WithoutResumeAPartialFileIsLeftOrForcedAway) {
  ResumeSources src;
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  const std::string before = kpe_test::read_file_bytes(partial);
  const ImportSummary s = run_import(request_for({src.dir.file("src")}, src.dir.file("c.h5")));
  ASSERT_TRUE(s.partial_left);
  kpe_test::expect_mentions(*s.partial_left, {"c.h5.partial", "--resume", "--force"});
  EXPECT_EQ(kpe_test::read_file_bytes(partial), before);
  ImportRequest forced = request_for({src.dir.file("src")}, src.dir.file("c.h5"));
  forced.force = true;
  EXPECT_FALSE(run_import(forced).partial_left);
  EXPECT_FALSE(fs::exists(partial));
}

}  // namespace
}  // namespace kpe
