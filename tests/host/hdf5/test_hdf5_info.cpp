// describe_h5: what `kpe info` shows of corpus, KP and other HDF5 files.
#include "host/hdf5/file_info.h"
#include "host/hdf5/h5.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;

TEST(Hdf5Info, DescribesACorpus) {
  TempDir dir;
  kpe::CorpusData data = kp17_corpus({4, 6});
  data.fps = 60;
  kpe::write_corpus(dir.file("c.h5"), data, false);
  const nlohmann::json d = kpe::describe_h5(dir.file("c.h5"));
  EXPECT_EQ(d["kind"], "corpus");
  EXPECT_EQ(d["summary"]["sequences"], 2);
  EXPECT_EQ(d["summary"]["source_frames"], 10);
  EXPECT_EQ(d["summary"]["kp_frames"], 2 + 3);
  EXPECT_EQ(d["summary"]["skeleton"], "kp17");
  EXPECT_EQ(d["attributes"]["fps"], 60.0);
  EXPECT_EQ(d["attributes"]["units"], "m");
  ASSERT_TRUE(d["datasets"].is_array());
  const auto joints = std::find_if(d["datasets"].begin(), d["datasets"].end(),
                                   [](const nlohmann::json& e) { return e["name"] == "/joints"; });
  ASSERT_NE(joints, d["datasets"].end());
  EXPECT_EQ((*joints)["shape"], nlohmann::json({10, 17, 3}));
  EXPECT_EQ((*joints)["type"], "float32");
  const std::string text = kpe::describe_h5_text(dir.file("c.h5"));
  expect_mentions(text, {dir.file("c.h5"), "corpus", "2 sequences", "/joints", "float32"});
}

TEST(Hdf5Info, ShowsTheRangeOfPerSequenceRates) {
  TempDir dir;
  kpe::CorpusData data = kp17_corpus({4, 6, 9});
  kpe::write_corpus(dir.file("plain.h5"), data, false);
  EXPECT_FALSE(kpe::describe_h5(dir.file("plain.h5"))["summary"].contains("sequence_fps"));
  data.sequence_fps = {60, 24, 20};
  kpe::write_corpus(dir.file("rates.h5"), data, false);
  const nlohmann::json d = kpe::describe_h5(dir.file("rates.h5"));
  EXPECT_EQ(d["summary"]["sequence_fps"]["min"], 20.0);
  EXPECT_EQ(d["summary"]["sequence_fps"]["max"], 60.0);
  EXPECT_EQ(d["summary"]["kp_frames"], 2 + 7 + 13);  // 4 at 60, 6 at 24, 9 at 20 fps
  expect_mentions(kpe::describe_h5_text(dir.file("rates.h5")), {"19 frames at 20.0..60.0 fps per sequence (22 at 30 fps)"});
}

TEST(Hdf5Info, DescribesAKpFile) {
  TempDir dir;
  const std::string path = dir.file("o.kp.h5");
  kpe::KpWriter writer(path, kp_header(kpe::KpCompression::scaleoffset_gzip, false), false, test_pool());
  const std::vector<int8_t> kp = kp_classes(100, kpe::kNumPhrases, 1);
  writer.append(kp.data(), nullptr, 100, std::vector<int64_t>{0, 40, 100}, std::vector<std::string>{"a", "b"});
  writer.commit();
  const nlohmann::json d = kpe::describe_h5(path);
  EXPECT_EQ(d["kind"], "kp");
  EXPECT_EQ(d["summary"]["frames"], 100);
  EXPECT_EQ(d["summary"]["phrases"], 392);
  EXPECT_EQ(d["summary"]["available_phrases"], 391);
  EXPECT_EQ(d["summary"]["compression"], "scaleoffset+gzip");
  EXPECT_EQ(d["attributes"]["device"], "test device");
  const auto kp_entry = std::find_if(d["datasets"].begin(), d["datasets"].end(),
                                     [](const nlohmann::json& e) { return e["name"] == "/kp"; });
  ASSERT_NE(kp_entry, d["datasets"].end());
  EXPECT_EQ((*kp_entry)["filters"], nlohmann::json({"scaleoffset", "deflate"}));
  expect_mentions(kpe::describe_h5_text(path), {"KP file", "100 frames", "scaleoffset+gzip"});
}

TEST(Hdf5Info, ReportsTheProblemOfABrokenCorpus) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    const float joints[6 * 17 * 3] = {};
    const hsize_t dims[3] = {6, 17, 3};
    const kpe::H5Handle space(H5Screate_simple(3, dims, nullptr));
    const kpe::H5Handle set(H5Dcreate2(file.get(), "joints", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT));
    H5Dwrite(set.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, joints);
  }
  const nlohmann::json d = kpe::describe_h5(path);
  EXPECT_EQ(d["kind"], "corpus");
  expect_mentions(d["problem"].get<std::string>(), {path, "missing attribute 'skeleton'"});
  expect_mentions(kpe::describe_h5_text(path), {"problem:", "missing attribute 'skeleton'"});
}

TEST(Hdf5Info, RefusesANonHdf5File) {
  TempDir dir;
  write_text_file(dir.file("x.txt"), "hello");
  expect_mentions(error_of([&] { kpe::describe_h5(dir.file("x.txt")); }),
                  {dir.file("x.txt"), "not an HDF5 file"});
}

}  // namespace
