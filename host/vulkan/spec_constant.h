// Specialization constants: values fixed when a pipeline is built (local
// size, table sizes, feature switches), so the driver compiles them in.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace kpe::vk {

struct SpecConstant {
  uint32_t id = 0;  // layout(constant_id = id) in GLSL
  std::variant<uint32_t, int32_t, float, bool> value;
};

// The 4 bytes Vulkan reads for the constant (bool as VkBool32).
uint32_t spec_constant_bits(const SpecConstant& constant);

// "0=u64,1=f1056964608": ids with types and bit patterns, sorted by id, for
// cache keys.
std::string spec_constants_key(std::vector<SpecConstant> constants);

}  // namespace kpe::vk
