// What a compute shader's SPIR-V says about its interface, read from the
// word stream at load time so that a kernel's bindings and push-constant
// size are written in one place (the GLSL), not repeated by hand on the host.
// Reads only what the runtime's pipelines use: storage buffers and storage
// texel buffers at set 0, one push-constant block, the workgroup size and the
// declared capabilities.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace kpe::vk {

// SPIR-V capability numbers the runtime checks against a kernel's requirements.
inline constexpr uint32_t kSpirvCapabilityInt64 = 11;

// One binding of set 0: a storage buffer, or a storage texel buffer (a GLSL
// imageBuffer) with the texel format its declaration names.
struct BindingDesc {
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  VkFormat texel_format = VK_FORMAT_UNDEFINED;  // storage texel buffers only

  bool operator==(const BindingDesc&) const = default;
};

struct ShaderInterface {
  std::vector<BindingDesc> bindings;  // bindings 0..N-1 of set 0, in order
  uint32_t push_constant_bytes = 0;  // 0: no push-constant block
  // Workgroup size as compiled; a dimension with a spec id takes the value of
  // that specialization constant when one is given.
  std::array<uint32_t, 3> local_size{1, 1, 1};
  std::array<std::optional<uint32_t>, 3> local_size_spec_ids;
  std::vector<uint32_t> capabilities;  // OpCapability operands, in order

  bool has_capability(uint32_t capability) const;
};

// Throws kpe::DeviceError naming `name` when the words are not a SPIR-V
// module, are truncated, or use an interface the runtime cannot bind
// (another descriptor set, uniform buffers, samplers, images other than
// buffers, texel formats other than r32f and rgba32f, gaps between bindings,
// push constants of a type whose size it does not know).
ShaderInterface reflect_spirv(std::span<const uint32_t> spirv, std::string_view name);

}  // namespace kpe::vk
