#include "host/vulkan/spec_constant.h"

#include <algorithm>
#include <bit>

namespace kpe::vk {

uint32_t spec_constant_bits(const SpecConstant& constant) {
  struct Bits {
    uint32_t operator()(uint32_t v) const { return v; }
    uint32_t operator()(int32_t v) const { return std::bit_cast<uint32_t>(v); }
    uint32_t operator()(float v) const { return std::bit_cast<uint32_t>(v); }
    uint32_t operator()(bool v) const { return v ? 1u : 0u; }
  };
  return std::visit(Bits{}, constant.value);
}

std::string spec_constants_key(std::vector<SpecConstant> constants) {
  static constexpr char kTypeTags[] = {'u', 'i', 'f', 'b'};
  std::sort(constants.begin(), constants.end(),
            [](const SpecConstant& a, const SpecConstant& b) { return a.id < b.id; });
  std::string key;
  for (const SpecConstant& constant : constants) {
    if (!key.empty()) key += ',';
    key += std::to_string(constant.id) + '=' + kTypeTags[constant.value.index()] +
           std::to_string(spec_constant_bits(constant));
  }
  return key;
}

}  // namespace kpe::vk
