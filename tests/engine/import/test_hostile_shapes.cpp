// Parameter arrays whose declared extents outrun the values they hold: a
// shape whose product overflows, a body model of no vertices whose other
// extents would size gigabytes. Each is refused naming the file and array.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/import/body_model.h"
#include "engine/import/named_arrays.h"
#include "tests/support/error_message.h"

namespace {

using kpe::Array;
using kpe::NamedArrays;

// 2^32 x 2^32 x 2 is 2^65 values, which wraps to 0 in 64 bits: the empty
// data used to pass as holding the whole shape.
TEST(HostileShapes, ShapeWhoseProductOverflowsDoesNotMatchItsValues) {
  NamedArrays arrays;
  arrays["poses"] = Array{{4294967296, 4294967296, 2}, {}};
  const std::string message =
      kpe_test::message_of<kpe::InputError>([&] { kpe::require_array(arrays, "poses", "m.npz"); });
  EXPECT_EQ(message, "m.npz: array 'poses' of shape [4294967296, 4294967296, 2] holds 0 values");
}

// No vertices: every array sized by them holds nothing, whatever shapedirs'
// betas or J_regressor's joints declare; 2^31 - 1 betas used to size a
// terabyte of joint shape directions.
TEST(HostileShapes, BodyModelWithoutVerticesIsRefused) {
  NamedArrays arrays;
  arrays["v_template"] = Array{{0, 3}, {}};
  arrays["shapedirs"] = Array{{0, 3, 2147483647}, {}};
  arrays["J_regressor"] = Array{{24, 0}, {}};
  std::vector<double> kintree(48, 0.0);
  kintree[0] = -1;
  for (int k = 0; k < 24; ++k) kintree[24 + k] = k;
  arrays["kintree_table"] = Array{{2, 24}, kintree};
  const std::string message = kpe_test::message_of<kpe::InputError>([&] { kpe::BodyModel(arrays, "model.npz"); });
  EXPECT_EQ(message, "model.npz: array 'v_template' has no vertices");
}

// An extent beyond an int (what counts are held in) is refused, not cut.
TEST(HostileShapes, BodyModelExtentBeyondAnIntIsRefused) {
  NamedArrays arrays;
  arrays["v_template"] = Array{{1, 3}, {0, 0, 0}};
  arrays["shapedirs"] = Array{{1, 3, 0}, {}};
  arrays["J_regressor"] = Array{{4294967320, 0}, {}};  // 2^32 + 24: cut to an int, an SMPL model
  const std::string message = kpe_test::message_of<kpe::InputError>([&] { kpe::BodyModel(arrays, "model.npz"); });
  EXPECT_NE(message.find("model.npz: array 'J_regressor' has shape [4294967320, 0]"), std::string::npos) << message;
}

}  // namespace
