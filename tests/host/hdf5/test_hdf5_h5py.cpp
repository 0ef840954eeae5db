// Interoperability with stock h5py, when a Python with h5py is installed
// (skipped otherwise): corpora written the way h5py users write them, and
// KP files read back by h5py through HDF5's own filters.
#include <algorithm>
#include <numeric>
#include <sstream>

#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;

// A float64 smpl corpus at 60 fps, y up, centimetres, int32 offsets, str
// names and texts (h5py stores them as variable-length UTF-8), an int fps
// attribute; argv[2] "fixed" stores names and attributes as fixed-length
// byte strings instead. Coordinate value: index * 0.001 in the flat array.
const char* kWriteCorpusScript = R"(
import sys, h5py, numpy as np
path, style = sys.argv[1], sys.argv[2]
lengths = [3, 5]
joints = (np.arange(sum(lengths) * 24 * 3, dtype=np.float64) * 0.001).reshape(-1, 24, 3)
with h5py.File(path, 'w') as f:
    f['joints'] = joints
    f['offsets'] = np.array([0, 3, 8], dtype=np.int32)
    names = ['walk ü', 'run']
    if style == 'fixed':
        f['names'] = np.array([n.encode() for n in names], dtype='S16')
        f.attrs['skeleton'] = np.bytes_(b'smpl')
        f.attrs['up_axis'] = np.bytes_(b'y')
    else:
        f.create_dataset('names', data=names, dtype=h5py.string_dtype())
        f.create_dataset('texts', data=['a person walks', 'a person runs'], dtype=h5py.string_dtype())
        f.attrs['skeleton'] = 'smpl'
        f.attrs['up_axis'] = 'y'
    f.attrs['fps'] = 60
    f.attrs['units'] = 'cm'
)";

// Prints the sum of /kp, the count of each class, the row count, the names
// and the sum of /indicators (0 when absent), one per line.
const char* kReadKpScript = R"(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], 'r') as f:
    kp = f['kp'][:]
    print(int(kp.astype(np.int64).sum()))
    print(int((kp == -1).sum()), int((kp == 0).sum()), int((kp == 1).sum()))
    print(kp.shape[0])
    print('|'.join(n.decode() if isinstance(n, bytes) else n for n in f['names'][:]))
    print(repr(float(f['indicators'][:].astype(np.float64).sum())) if 'indicators' in f else 0)
)";

class Hdf5H5py : public ::testing::Test {
 protected:
  void SetUp() override {
    static const std::optional<std::string> python = python_with_h5py();  // probed once
    python_ = python;
    if (!python_) GTEST_SKIP() << "no Python with h5py";
  }
  std::optional<std::string> python_;
  TempDir dir;
};

void expect_h5py_corpus(const std::string& path, bool with_texts) {
  const kpe::CorpusReader reader = kpe::CorpusReader::open(path);
  EXPECT_EQ(reader.skeleton().name, "smpl");
  EXPECT_EQ(reader.format().fps, 60.0);
  EXPECT_EQ(reader.format().up, kpe::UpAxis::y);
  EXPECT_EQ(reader.format().metres_per_unit, 0.01);
  EXPECT_EQ(reader.names(), (std::vector<std::string>{"walk ü", "run"}));
  EXPECT_EQ(reader.texts().size(), with_texts ? 2u : 0u);
  const kpe::MotionBatch b = reader.read(0, 2, test_pool());
  // 60 fps: every other frame; 3 frames -> 2, 5 frames -> 3.
  EXPECT_EQ(b.offsets, (std::vector<int64_t>{0, 2, 5}));
  // Sequence 'run' KP frame 1 = source frame 3 + 2 = 5; its pelvis (smpl
  // joint 0) at source (x, y, z) -> (x, -z, y) metres.
  const double base = (5 * 24 + 0) * 3 * 0.001;
  const float* pelvis = b.joints.data() + (2 + 1) * kpe::kNumJoints * 3;
  EXPECT_NEAR(pelvis[0], base * 0.01, 1e-7);
  EXPECT_NEAR(pelvis[1], -(base + 0.002) * 0.01, 1e-7);
  EXPECT_NEAR(pelvis[2], (base + 0.001) * 0.01, 1e-7);
}

TEST_F(Hdf5H5py, ReadsAnH5pyCorpusWithVariableLengthStrings) {
  const std::string path = dir.file("h5py.h5");
  run_python(*python_, dir, kWriteCorpusScript, path + " vlen");
  expect_h5py_corpus(path, true);
}

TEST_F(Hdf5H5py, ReadsAnH5pyCorpusWithFixedLengthStrings) {
  const std::string path = dir.file("h5py.h5");
  run_python(*python_, dir, kWriteCorpusScript, path + " fixed");
  expect_h5py_corpus(path, false);
}

class Hdf5H5pyKp : public Hdf5H5py, public ::testing::WithParamInterface<kpe::KpCompression> {};

TEST_P(Hdf5H5pyKp, StockH5pyReadsTheKpFile) {
  const std::string path = dir.file("out.kp.h5");
  const bool with_indicators = GetParam() != kpe::KpCompression::scaleoffset;
  const int64_t frames = 5000;
  const std::vector<int8_t> kp = kp_classes(frames, kpe::kNumPhrases, 3);
  const std::vector<float> ind = indicator_values(frames, kpe::kNumPhrases, 4);
  {
    kpe::KpWriter writer(path, kp_header(GetParam(), with_indicators), false, test_pool());
    writer.append(kp.data(), with_indicators ? ind.data() : nullptr, frames, std::vector<int64_t>{0, 1200, frames},
                  std::vector<std::string>{"walk-ü", "run"});
    writer.commit();
  }
  std::istringstream out(run_python(*python_, dir, kReadKpScript, path));
  int64_t sum = 0, minus = 0, zero = 0, plus = 0, rows = 0;
  std::string names;
  double indicator_sum = 0;
  out >> sum >> minus >> zero >> plus >> rows >> names >> indicator_sum;
  EXPECT_EQ(sum, std::accumulate(kp.begin(), kp.end(), int64_t{0}));
  EXPECT_EQ(minus, std::count(kp.begin(), kp.end(), -1));
  EXPECT_EQ(zero, std::count(kp.begin(), kp.end(), 0));
  EXPECT_EQ(plus, std::count(kp.begin(), kp.end(), 1));
  EXPECT_EQ(rows, frames);
  EXPECT_EQ(names, "walk-ü|run");
  if (with_indicators) {
    EXPECT_NEAR(indicator_sum, std::accumulate(ind.begin(), ind.end(), 0.0), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, Hdf5H5pyKp,
                         ::testing::Values(kpe::KpCompression::none, kpe::KpCompression::scaleoffset,
                                           kpe::KpCompression::scaleoffset_gzip, kpe::KpCompression::gzip),
                         [](const auto& info) {
                           std::string name(kpe::kp_compression_id(info.param));
                           std::replace(name.begin(), name.end(), '+', '_');
                           return name;
                         });

}  // namespace
