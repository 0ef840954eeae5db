// Tensor views: sizes from shapes and element types, and their bindings.
#include <gtest/gtest.h>

#include "engine/base/error.h"
#include "host/vulkan/tensor_view.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe::vk {
namespace {

using TensorViews = testing::VulkanTest;

TEST(TensorView, SizesFromShapeAndType) {
  const TensorView joints{nullptr, 0, {3, 17, 3}, ElementType::float32};
  EXPECT_EQ(joints.elements(), 153);
  EXPECT_EQ(joints.bytes(), 612u);
  EXPECT_EQ(joints.describe(), "float32[3, 17, 3]");
  EXPECT_EQ((TensorView{nullptr, 0, {2, 392}, ElementType::int8}.bytes()), 784u);
  EXPECT_EQ((TensorView{nullptr, 0, {5}, ElementType::uint64}.bytes()), 40u);
  EXPECT_EQ((TensorView{nullptr, 0, {7}, ElementType::float16}.bytes()), 14u);
  EXPECT_EQ((TensorView{nullptr, 0, {}, ElementType::uint32}.bytes()), 4u);  // a scalar
  EXPECT_EQ((TensorView{nullptr, 0, {4, 0}, ElementType::uint32}.bytes()), 0u);
  EXPECT_THROW((TensorView{nullptr, 0, {2, -1}, ElementType::int8}.bytes()), DeviceError);
}

TEST_F(TensorViews, BindingCoversExactlyTheView) {
  const Buffer buffer = context().create_buffer(1024);
  // 240 + 784 = 1024: the view ends where the buffer does.
  const BufferBinding b = TensorView{&buffer, 240, {2, 392}, ElementType::int8}.binding();
  EXPECT_EQ(b.buffer, &buffer);
  EXPECT_EQ(b.offset, 240u);
  EXPECT_EQ(b.range, 784u);
  try {
    TensorView{&buffer, 241, {2, 392}, ElementType::int8}.binding();
    ADD_FAILURE() << "expected an error";
  } catch (const DeviceError& error) {
    EXPECT_NE(std::string(error.what()).find("tensor int8[2, 392] (784 bytes at offset 241) overruns its 1 KiB buffer"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW((TensorView{nullptr, 0, {1}, ElementType::int8}.binding()), DeviceError);
}

}  // namespace
}  // namespace kpe::vk
