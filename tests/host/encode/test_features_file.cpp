// FeaturesFile (host/encode/features_file.h) on each layout: /x with or
// without /names and /labels, kpe decode's /out and /kp, KP files; each
// refusal one InputError naming the file and the item.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "engine/decode/decoder_config.h"
#include "host/decode/decode_output.h"
#include "host/encode/features_file.h"
#include "tests/engine/encode/tiny_encoders.h"
#include "tests/host/encode/features_support.h"
#include "tests/support/error_message.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using encode::Architecture;
using encode::EncoderWeights;
using kpe_test::kp_classes;
using kpe_test::kp_header;
using kpe_test::message_of;
using kpe_test::test_pool;
using kpe_test::TempDir;
using test::tiny_encoder;

encode::EncoderConfig checked_config(Architecture a = Architecture::temos, int classes = 3, int64_t rows = 12) {
  EncoderWeights w = tiny_encoder(a, classes, rows);
  encode::check_weights(w, "w.h5");
  return w.config;
}

std::string features_refusal(const std::string& path, const encode::EncoderConfig& config) {
  return message_of<InputError>([&] { FeaturesFile f(path, config); });
}

TEST(FeaturesFile, ReadsSequencesInBatches) {
  TempDir dir;
  const std::string path = dir.file("x.h5");
  test::Features f = test::three_sequences();
  f.labels = {2, 0, 1};
  write_features(path, f);
  const FeaturesFile file(path, checked_config());
  EXPECT_EQ(file.rows_item(), "/x");
  EXPECT_EQ(file.count(), 3);
  EXPECT_EQ(file.names(), f.names);
  EXPECT_EQ(file.offsets(), f.offsets);
  EXPECT_TRUE(file.has_labels());
  EXPECT_EQ(file.labels(), f.labels);  // passed to the output even for an encoder without classes
  EXPECT_EQ(file.read_sequences(1, 2), std::vector<float>(f.x.begin() + 10, f.x.end()));
  EXPECT_EQ(file.read_sequences(0, 1), std::vector<float>(f.x.begin(), f.x.begin() + 10));

  f.names.clear();
  f.labels.clear();
  write_features(dir.file("unnamed.h5"), f);
  const FeaturesFile unnamed(dir.file("unnamed.h5"), checked_config());
  EXPECT_EQ(unnamed.names(), (std::vector<std::string>{"0", "1", "2"}));
  EXPECT_FALSE(unnamed.has_labels());
}

TEST(FeaturesFile, RefusesBadOffsetsWidthsAndLabels) {
  TempDir dir;
  const std::string path = dir.file("x.h5");
  const encode::EncoderConfig temos = checked_config();
  test::Features f = test::three_sequences();
  write_features(path, f);
  test::delete_dataset(path, "offsets");
  EXPECT_EQ(features_refusal(path, temos), path + ": missing dataset '/offsets'");

  f = test::three_sequences();
  f.offsets = {1, 2, 5, 6};
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, temos), path + ": dataset '/offsets' must start at 0, not 1");
  f.offsets = {0, 4, 3, 6};
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, temos), path + ": sequence 'run': dataset '/offsets' decreases (4 then 3)");
  f.offsets = {0, 2, 2, 6};
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, temos), path + ": sequence 'run' has 0 frames (at least 1 needed)");
  f.offsets = {0, 2, 5};
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, temos), path + ": dataset '/names' has 3 entries but '/offsets' describes 2 sequences");

  f = test::three_sequences();
  f.width = 6;
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, temos), path + ": dataset '/x' has 6 columns, but the encoder's input_dim is 5");

  f = test::three_sequences();
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, checked_config(Architecture::actor, 3)),
            path + ": the encoder is class-conditional (actor, 3 classes) and needs /labels, one per sequence; "
                   "none are given");
  f.labels = {0, 1};
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, temos), path + ": dataset '/labels' has 2 entries but '/offsets' describes 3 sequences");
  f.labels = {0, 3, 1};
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, checked_config(Architecture::actor, 3)), path + ": /labels[1] is 3, outside 0..2");

  // An mld table of 5 rows encodes 3 frames after its two tokens.
  f = test::three_sequences();
  f.offsets = {0, 2, 6};
  f.names = {"a", "b"};
  write_features(path, f);
  EXPECT_EQ(features_refusal(path, checked_config(Architecture::mld, 0, 5)),
            path + ": sequence 'b' has 4 frames (/offsets[1] 2 to 6), outside 1..3 (the positional table less the "
                   "distribution tokens)");

  write_features(path, test::three_sequences(), "joints");
  EXPECT_EQ(features_refusal(path, temos),
            path + ": missing dataset '/x' (the rows to encode, or kpe decode's '/out')");
}

TEST(FeaturesFile, ANonFiniteValueIsNamedByItsSequenceAndFrame) {
  TempDir dir;
  const std::string path = dir.file("x.h5");
  test::Features f = test::three_sequences();
  f.x[5 * 3 + 4] = std::nanf("");  // row 3: frame 1 of 'run'
  write_features(path, f);
  const FeaturesFile file(path, checked_config());
  EXPECT_NO_THROW(file.read_sequences(0, 1));
  EXPECT_EQ(message_of<InputError>([&] { file.read_sequences(1, 2); }),
            path + ": dataset '/x' row 3 (sequence 'run' frame 1) column 4 is nan, not a finite number");
}

TEST(FeaturesFile, RowsTheFileDoesNotStoreAreRefusedOnOpen) {
  TempDir dir;
  const std::string path = dir.file("x.h5");
  write_features(path, test::three_sequences());
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    H5Ldelete(file.get(), "x", H5P_DEFAULT);
    const hsize_t dims[2] = {200000000, 5}, chunk[2] = {4096, 5};
    const H5Handle space(H5Screate_simple(2, dims, nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 2, chunk);
    H5Pset_deflate(dcpl.get(), 6);
    H5Handle(H5Dcreate2(file.get(), "x", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  }
  const std::string error = features_refusal(path, checked_config());
  EXPECT_NE(error.find(path + ": dataset '/x' declares 1000000000 values"), std::string::npos) << error;
}

TEST(FeaturesFile, ReadsWhatKpeDecodeWrites) {
  TempDir dir;
  const std::string path = dir.file("decoded.h5");
  const test::Features f = test::three_sequences();
  std::vector<int8_t> classes(f.x.size());
  for (size_t i = 0; i < classes.size(); ++i) classes[i] = static_cast<int8_t>(static_cast<int>(i % 3) - 1);
  {
    DecodeOutputFile out(path, path, 6, 5, /*has_kp=*/true);
    out.write_rows(0, 6, f.x, classes);
    out.finish(f.offsets, f.names, {"cpu", "actor", "kp", "w.h5", "z.h5", 1e-4, true});
  }
  const FeaturesFile raw(path, checked_config());
  EXPECT_EQ(raw.rows_item(), "/out");
  EXPECT_EQ(raw.names(), f.names);
  EXPECT_EQ(raw.read_sequences(0, 3), f.x);

  encode::EncoderConfig kp = checked_config();
  kp.input = encode::InputKind::kp;
  const FeaturesFile indicators(path, kp);
  EXPECT_EQ(indicators.rows_item(), "/kp");
  const std::vector<float> rows = indicators.read_sequences(0, 3);
  EXPECT_EQ(rows, std::vector<float>(classes.begin(), classes.end()));

  // A /kp of values that are not classes.
  classes[7] = 5;
  {
    DecodeOutputFile out(path + "2", path + "2", 6, 5, true);
    out.write_rows(0, 6, f.x, classes);
    out.finish(f.offsets, f.names, {"cpu", "actor", "kp", "w.h5", "z.h5", 1e-4, true});
  }
  const FeaturesFile bad(path + "2", kp);
  EXPECT_EQ(message_of<InputError>([&] { bad.read_sequences(0, 3); }),
            path + "2: dataset '/kp' row 1 column 2: value 5 is not a class (-1, 0 or 1)");
}

TEST(FeaturesFile, ReadsAKpFileForAKpEncoder) {
  TempDir dir;
  const std::string path = dir.file("kp.h5");
  const KpFileHeader header = kp_header(KpCompression::scaleoffset_gzip, false);
  const int width = static_cast<int>(header.phrases.size());
  const std::vector<int8_t> classes = kp_classes(7, width, 5);
  {
    KpWriter writer(path, header, false, test_pool());
    const std::vector<int64_t> offsets{0, 4, 7};
    const std::vector<std::string> names{"a", "b"};
    writer.append(classes.data(), nullptr, 7, offsets, names);
    writer.commit();
  }
  EncoderWeights w = tiny_encoder(Architecture::temos);
  w.config.input = encode::InputKind::kp;
  w.config.input_dim = width;
  w.tensors["skel_embedding.weight"] = {{4, width}, std::vector<float>(4 * width, 0.01f)};
  encode::check_weights(w, "w.h5");
  const FeaturesFile file(path, w.config);
  EXPECT_EQ(file.rows_item(), "/kp");
  EXPECT_EQ(file.names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(file.read_sequences(1, 1), std::vector<float>(classes.begin() + 4 * width, classes.end()));
  // An encoder of other rows finds no /x there.
  w.config.input = encode::InputKind::raw;
  EXPECT_EQ(features_refusal(path, w.config), path + ": missing dataset '/x' (the rows to encode, or kpe decode's '/out')");
  w.config.input = encode::InputKind::kp;
  w.config.input_dim = 5;
  EXPECT_EQ(features_refusal(path, w.config),
            path + ": dataset '/kp' has " + std::to_string(width) + " columns, but the encoder's input_dim is 5");
}

}  // namespace
}  // namespace kpe
