// The kpe command line against inputs that used to trap it: FIFOs (refused,
// never blocking: the ctest timeout catches a regression), an output that
// is the input under any spelling (refused, the input untouched), empty
// output paths (refused before the run), option ranges in plain words.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using kpe_test::CliRun;
using kpe_test::read_file_bytes;
using kpe_test::TempDir;

CliRun kpe(const TempDir& dir, const std::string& args) { return kpe_test::run_kpe(dir, args); }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class CliInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    kpe::write_corpus(corpus, kpe::corpus_data_of(kpe::synthetic_corpus({3, 20, 40, 5})), false);
  }
  TempDir dir;
  std::string corpus = dir.file("corpus.h5");
};

TEST_F(CliInputs, FifoInputIsRefusedByEveryReader) {
  const std::string fifo = dir.file("fifo.h5");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& args : {"info " + fifo, "extract " + fifo + " -o " + dir.file("kp.h5") + " -q",
                                  "verify " + fifo, "describe " + fifo}) {
    const CliRun run = kpe(dir, args);
    EXPECT_EQ(run.status, 1) << args;
    EXPECT_TRUE(has(run.err, fifo + ": not a regular file (a FIFO)")) << args << ": " << run.err;
  }
  const std::string npy = dir.file("fifo.npy");
  ASSERT_EQ(mkfifo(npy.c_str(), 0600), 0);
  const CliRun import = kpe(dir, "import " + npy + " -o " + dir.file("c2.h5") + " -q");
  EXPECT_NE(import.status, 0);
  EXPECT_TRUE(has(import.err, npy + ": not a regular file (a FIFO)")) << import.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("c2.h5")));
}

// -o naming the input, however spelled, with --force: refused, the corpus
// byte for byte as before.
TEST_F(CliInputs, OutputThatIsTheInputIsRefused) {
  const std::string before = read_file_bytes(corpus);
  std::filesystem::create_hard_link(corpus, dir.file("hard.h5"));
  std::filesystem::create_symlink(corpus, dir.file("soft.h5"));
  for (const std::string& output : {corpus, dir.path().string() + "/./corpus.h5", dir.file("hard.h5"),
                                    dir.file("soft.h5")}) {
    const CliRun run = kpe(dir, "extract " + corpus + " -o " + output + " --force --device cpu -q");
    EXPECT_EQ(run.status, 1) << output;
    EXPECT_TRUE(has(run.err, output + ": is the input " + corpus + "; kpe never writes over its input"))
        << run.err;
  }
  // ./corpus.h5 relative to the working folder.
  const std::string command = "cd '" + dir.path().string() + "' && '" KPE_BINARY
                              "' extract corpus.h5 -o ./corpus.h5 --force --device cpu -q 2>/dev/null";
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_EQ(read_file_bytes(corpus), before);
}

TEST_F(CliInputs, ImportOutputThatIsASourceIsRefused) {
  const std::string npy = dir.file("walk.npy");
  kpe_test::write_text_file(npy, "not really an array");
  const std::string before = read_file_bytes(npy);
  const CliRun run = kpe(dir, "import " + npy + " -o " + npy + " --force -q");
  EXPECT_EQ(run.status, 1);
  EXPECT_TRUE(has(run.err, "is the input")) << run.err;
  EXPECT_EQ(read_file_bytes(npy), before);
}

// Refused when the options are parsed, before any input is read.
TEST_F(CliInputs, EmptyOutputPathIsRefusedUpFront) {
  for (const std::string& args : {"extract " + corpus + " -o '' -q", std::string("sample -o ''"),
                                  "import " + corpus + " -o ''", std::string("kpg prompts -o ''")}) {
    const CliRun run = kpe(dir, args);
    EXPECT_NE(run.status, 0) << args;
    EXPECT_TRUE(has(run.err, "the output path is empty")) << args << ": " << run.err;
  }
  EXPECT_EQ(dir.entries().size(), 1u);  // the corpus alone: no temp file, no output
}

TEST_F(CliInputs, RangeErrorsSayWhatIsAccepted) {
  const CliRun threshold = kpe(dir, "extract " + corpus + " -o " + dir.file("k.h5") + " --threshold -1");
  EXPECT_NE(threshold.status, 0);
  EXPECT_TRUE(has(threshold.err, "--threshold: must be a number >= 0, not -1")) << threshold.err;
  const CliRun memory = kpe(dir, "verify " + corpus + " --memory 8");
  EXPECT_NE(memory.status, 0);
  EXPECT_TRUE(has(memory.err, "--memory: must be an integer from 16 to 1048576, not 8")) << memory.err;
  for (const CliRun& run : {threshold, memory}) EXPECT_FALSE(has(run.err, "e+308")) << run.err;
}

}  // namespace
