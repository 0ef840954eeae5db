// The SMPL-X expression moves joints: smplx adds it to the shaped template
// before J_regressor, v_shaped = v_template + shapedirs[..., :betas] @ betas
// + expr_dirs @ expression, with expr_dirs the shapedirs columns after the
// shape space (300 of them in the 2020 models, 10 in the older). Checked
// against that formula written out in NumPy on random synthetic models of
// both widths, through the Motion-X and stage II sequence readers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/import/body_model.h"
#include "engine/import/smpl_sequences.h"
#include "engine/io/npy.h"
#include "tests/support/numpy_python.h"

namespace {

using kpe::Array;
using kpe::BodyModel;
using kpe::NamedArrays;

constexpr int kJoints = 55, kFrames = 4;

// For each model width B: a random model (40 vertices, a chain of 55
// joints), 16 betas, a Motion-X-wide expression [T, 50] (its 10 first rows
// repeat frame 0's, so runs of one expression are exercised), and the
// joints smplx's formula gives with zero poses (and with 10 betas only).
constexpr const char* kNumpyExpression = R"(
import numpy as np, sys
d = sys.argv[1]
rng = np.random.default_rng(11)
V, J, T = 40, 55, 4
for B in (400, 20):
    shape_space, expression_space = (300, 100) if B >= 400 else (10, 10)
    v_template = rng.normal(0, 0.5, (V, 3))
    shapedirs = rng.normal(0, 0.02, (V, 3, B))
    J_regressor = rng.uniform(0, 1, (J, V))
    J_regressor /= J_regressor.sum(1, keepdims=True)
    betas = rng.normal(0, 1, 16)
    expression = rng.normal(0, 1, (T, 50))
    expression[1] = expression[0]
    trans = rng.normal(0, 1, (T, 3))
    # smplx SMPLX.forward: shape_components = cat(betas, expression) against
    # cat(shapedirs[:, :, :num_betas], shapedirs[:, :, start:start + num_expression]).
    ne = min(expression.shape[1], expression_space)
    def joints_with(b):
        nb = min(len(b), shape_space)
        dirs = np.concatenate([shapedirs[:, :, :nb], shapedirs[:, :, shape_space:shape_space + ne]], axis=2)
        return np.stack([J_regressor @ (v_template + dirs @ np.concatenate([b[:nb], expression[f, :ne]])) + trans[f]
                         for f in range(T)])
    # joints10: shaped by the first 10 betas only, as Motion-X stores them.
    for name, a in dict(v_template=v_template, shapedirs=shapedirs, J_regressor=J_regressor, betas=betas,
                        expression=expression, trans=trans, joints=joints_with(betas),
                        joints10=joints_with(betas[:10])).items():
        np.save(f'{d}/{name}_{B}.npy', a)
)";

class BodyModelExpression : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!kpe_test::has_numpy_python()) GTEST_SKIP() << "no /usr/bin/python3 with NumPy";
    dir_ = std::filesystem::temp_directory_path() / ("kpe_expr_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    kpe_test::run_numpy_script(dir_, kNumpyExpression, dir_.string());
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

  Array load(const std::string& name, int width) const {
    const kpe::NpyArray<double> a = kpe::read_npy_file<double>((dir_ / (name + "_" + std::to_string(width) + ".npy")).string());
    return {a.shape, a.data};
  }

  BodyModel model(int width) const {
    NamedArrays a;
    a["v_template"] = load("v_template", width);
    a["shapedirs"] = load("shapedirs", width);
    a["J_regressor"] = load("J_regressor", width);
    Array& kt = a["kintree_table"];
    kt.shape = {2, kJoints};
    for (int j = 0; j < kJoints; ++j) kt.data.push_back(j == 0 ? -1 : j - 1);
    for (int j = 0; j < kJoints; ++j) kt.data.push_back(j);
    return BodyModel(a, "SMPLX_NEUTRAL.npz");
  }

  void expect_joints(const kpe::PosedSequence& s, const std::string& name, int width) const {
    const Array want = load(name, width);
    ASSERT_EQ(s.joints.size(), want.data.size());
    for (size_t i = 0; i < want.data.size(); ++i) EXPECT_NEAR(s.joints[i], want.data[i], 1e-5) << "value " << i;
  }

  std::filesystem::path dir_;
};

TEST_F(BodyModelExpression, DirectionsSplitAsSmplxDoes) {
  const BodyModel full = model(400), old = model(20);
  EXPECT_EQ(full.num_shape_directions(), 300);
  EXPECT_EQ(full.num_expression_directions(), 100);
  EXPECT_EQ(old.num_shape_directions(), 10);
  EXPECT_EQ(old.num_expression_directions(), 10);
}

// An AMASS SMPL-X stage II file with 16 betas and an expression per frame:
// the 2020 model takes all 16 betas and 50 expression coefficients, the older
// one 10 of each.
TEST_F(BodyModelExpression, StageiiJointsFollowTheExpression) {
  for (int width : {400, 20}) {
    SCOPED_TRACE(width);
    NamedArrays a;
    a["root_orient"] = {{kFrames, 3}, std::vector<double>(kFrames * 3, 0.0)};
    a["pose_body"] = {{kFrames, 63}, std::vector<double>(kFrames * 63, 0.0)};
    a["pose_jaw"] = {{kFrames, 3}, std::vector<double>(kFrames * 3, 0.0)};
    a["pose_hand"] = {{kFrames, 90}, std::vector<double>(kFrames * 90, 0.0)};
    a["trans"] = load("trans", width);
    a["betas"] = load("betas", width);
    a["expression"] = load("expression", width);
    a["mocap_frame_rate"] = {{}, {120.0}};
    const kpe::SmplSequence seq = kpe::read_smpl_sequence(a, "walk_stageii.npz");
    EXPECT_EQ(seq.expression_width, 50);
    expect_joints(kpe::pose_smpl_sequence(model(width), seq), "joints", width);
  }
}

// Motion-X smplx_322: face_expr (columns 159:209) is the expression;
// face_shape (209:309) is read by no smplx model and moves nothing.
TEST_F(BodyModelExpression, MotionXFaceExpressionMovesJoints) {
  const int width = 400;
  const Array betas = load("betas", width), expression = load("expression", width), trans = load("trans", width);
  NamedArrays a;
  Array& m = a["smplx_322"];
  m.shape = {kFrames, 322};
  m.data.assign(kFrames * 322, 0.0);
  for (int f = 0; f < kFrames; ++f) {
    for (int c = 0; c < 50; ++c) m.data[f * 322 + 159 + c] = expression.data[f * 50 + c];
    for (int c = 209; c < 309; ++c) m.data[f * 322 + c] = 0.7;
    for (int c = 0; c < 3; ++c) m.data[f * 322 + 309 + c] = trans.data[f * 3 + c];
    for (int c = 0; c < 10; ++c) m.data[f * 322 + 312 + c] = betas.data[c];
  }
  const kpe::SmplSequence seq = kpe::read_smpl_sequence(a, "clip.npz");
  const kpe::PosedSequence s = kpe::pose_smpl_sequence(model(width), seq);
  expect_joints(s, "joints10", width);
  // And the expression does move them: without it, the joints differ.
  for (int f = 0; f < kFrames; ++f)
    for (int c = 0; c < 50; ++c) m.data[f * 322 + 159 + c] = 0.0;
  const kpe::PosedSequence neutral = kpe::pose_smpl_sequence(model(width), kpe::read_smpl_sequence(a, "clip.npz"));
  double moved = 0;
  for (size_t i = 0; i < s.joints.size(); ++i) moved = std::max(moved, double(std::abs(s.joints[i] - neutral.joints[i])));
  EXPECT_GT(moved, 0.01);
}

// A model with only the 10 shape directions cannot show an expression: the
// joints are the neutral face's, and a note says the expression was ignored.
TEST(BodyModelExpressionless, ExpressionIgnoredWithANote) {
  NamedArrays a;
  a["v_template"] = {{2, 3}, {0, 0, 0, 0, 0, 1}};
  a["shapedirs"] = {{2, 3, 10}, std::vector<double>(60, 0.1)};
  a["J_regressor"] = {{kJoints, 2}, std::vector<double>(kJoints * 2, 0.5)};
  Array& kt = a["kintree_table"];
  kt.shape = {2, kJoints};
  for (int j = 0; j < kJoints; ++j) kt.data.push_back(j == 0 ? -1 : j - 1);
  for (int j = 0; j < kJoints; ++j) kt.data.push_back(j);
  const BodyModel model(a, "SMPLX_SHAPE_ONLY.npz");
  EXPECT_EQ(model.num_expression_directions(), 0);
  NamedArrays m;
  m["smplx_322"] = {{1, 322}, std::vector<double>(322, 0.0)};
  m["smplx_322"].data[159] = 1.0;
  const kpe::PosedSequence s = kpe::pose_smpl_sequence(model, kpe::read_smpl_sequence(m, "clip.npz"));
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_NE(s.notes[0].find("clip.npz: an expression, but SMPLX_SHAPE_ONLY.npz has no expression directions"),
            std::string::npos)
      << s.notes[0];
  for (int j = 0; j < kJoints; ++j) EXPECT_FLOAT_EQ(s.joints[j * 3 + 2], 0.5f) << j;
}

}  // namespace
