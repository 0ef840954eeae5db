#include "host/vulkan/spirv_reflect.h"

#include <algorithm>
#include <map>
#include <string>
#include <unordered_map>

#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

constexpr uint32_t kMagic = 0x07230203;
constexpr uint32_t kHeaderWords = 5;

// Opcodes, decorations and enumerants of the SPIR-V specification.
enum Op : uint32_t {
  OpExecutionMode = 16,
  OpCapability = 17,
  OpTypeBool = 20,
  OpTypeInt = 21,
  OpTypeFloat = 22,
  OpTypeVector = 23,
  OpTypeMatrix = 24,
  OpTypeArray = 28,
  OpTypeRuntimeArray = 29,
  OpTypeImage = 25,
  OpTypeSampledImage = 27,
  OpTypeStruct = 30,
  OpTypePointer = 32,
  OpConstant = 43,
  OpConstantComposite = 44,
  OpSpecConstant = 50,
  OpSpecConstantComposite = 51,
  OpVariable = 59,
  OpDecorate = 71,
  OpMemberDecorate = 72,
  OpExecutionModeId = 331,
};
enum Decoration : uint32_t {
  SpecId = 1,
  Block = 2,
  BufferBlock = 3,
  ArrayStride = 6,
  BuiltIn = 11,
  Binding = 33,
  DescriptorSet = 34,
  Offset = 35,
};
constexpr uint32_t kBuiltInWorkgroupSize = 25;
constexpr uint32_t kExecutionModeLocalSize = 17;
constexpr uint32_t kExecutionModeLocalSizeId = 38;
enum StorageClass : uint32_t {
  UniformConstant = 0,
  Uniform = 2,
  PushConstant = 9,
  StorageBuffer = 12,
};

struct Type {
  uint32_t op = 0;
  std::vector<uint32_t> operands;  // the instruction's words after the result id
};

struct Decorations {
  std::optional<uint32_t> set, binding, array_stride, builtin, spec_id;
  bool block = false, buffer_block = false;
};

struct Variable {
  uint32_t id, pointer_type, storage_class;
};

// The module's declarations the interface is computed from.
struct Module {
  std::string shader;
  std::unordered_map<uint32_t, Type> types;
  std::unordered_map<uint32_t, uint32_t> constants;  // scalar constants: first value word
  std::unordered_map<uint32_t, std::vector<uint32_t>> composites;
  std::unordered_map<uint32_t, Decorations> decorations;
  std::unordered_map<uint32_t, std::unordered_map<uint32_t, uint32_t>> member_offsets;
  std::vector<Variable> variables;
  std::optional<std::array<uint32_t, 3>> local_size, local_size_ids;
  std::vector<uint32_t> capabilities;

  [[noreturn]] void error(const std::string& problem) const { fail(shader + ": " + problem); }

  const Type& type(uint32_t id) const {
    auto it = types.find(id);
    if (it == types.end()) error("id " + std::to_string(id) + " is used as a type but not declared as one");
    return it->second;
  }

  uint32_t constant(uint32_t id) const {
    auto it = constants.find(id);
    if (it == constants.end()) error("id " + std::to_string(id) + " is used as a constant but not declared as one");
    return it->second;
  }

  const Decorations& decorations_of(uint32_t id) const {
    static const Decorations none;
    auto it = decorations.find(id);
    return it == decorations.end() ? none : it->second;
  }

  // Bytes a push-constant member of type `id` occupies, from Offset and
  // ArrayStride decorations (std430/std140 layouts are explicit in SPIR-V).
  uint32_t size_of(uint32_t id) const {
    const Type& t = type(id);
    switch (t.op) {
      case OpTypeInt:
      case OpTypeFloat:
        return t.operands[0] / 8;
      case OpTypeVector:
        return t.operands[1] * size_of(t.operands[0]);
      case OpTypeArray: {
        std::optional<uint32_t> stride = decorations_of(id).array_stride;
        if (!stride) error("push-constant array type " + std::to_string(id) + " has no ArrayStride");
        return constant(t.operands[1]) * *stride;
      }
      case OpTypeStruct: {
        uint32_t end = 0;
        auto offsets = member_offsets.find(id);
        for (uint32_t m = 0; m < t.operands.size(); ++m) {
          if (offsets == member_offsets.end() || !offsets->second.count(m))
            error("push-constant struct " + std::to_string(id) + " member " + std::to_string(m) + " has no Offset");
          end = std::max(end, offsets->second.at(m) + size_of(t.operands[m]));
        }
        return end;
      }
      default:
        error("push constants use a type (opcode " + std::to_string(t.op) +
              ") whose size the reflector does not know; use scalars, vectors, arrays or structs of them");
    }
  }

  // The struct a variable's pointer type points to.
  uint32_t pointee(const Variable& v) const {
    const Type& pointer = type(v.pointer_type);
    if (pointer.op != OpTypePointer) error("variable " + std::to_string(v.id) + " does not have a pointer type");
    return pointer.operands[1];
  }
};

// Words of one instruction, operands checked to exist before use.
struct Instruction {
  uint32_t op;
  std::span<const uint32_t> operands;  // after the opcode word
  const Module& module;
  size_t at;  // word index, for messages

  void require(size_t count) const {
    if (operands.size() < count)
      module.error("instruction (opcode " + std::to_string(op) + ") at word " + std::to_string(at) +
                   " has too few operands");
  }
  uint32_t operator[](size_t i) const {
    require(i + 1);
    return operands[i];
  }
};

void record(const Instruction& in, Module& m) {
  switch (in.op) {
    case OpCapability:
      m.capabilities.push_back(in[0]);
      break;
    case OpExecutionMode:
      if (in[1] == kExecutionModeLocalSize) m.local_size = std::array<uint32_t, 3>{in[2], in[3], in[4]};
      break;
    case OpExecutionModeId:
      if (in[1] == kExecutionModeLocalSizeId) m.local_size_ids = std::array<uint32_t, 3>{in[2], in[3], in[4]};
      break;
    case OpTypeBool:
    case OpTypeInt:
    case OpTypeFloat:
    case OpTypeVector:
    case OpTypeMatrix:
    case OpTypeArray:
    case OpTypeRuntimeArray:
    case OpTypeStruct:
    case OpTypePointer:
    case OpTypeImage:
    case OpTypeSampledImage:
      // Operands size_of(), pointee() and texel_binding() read later.
      in.require(in.op == OpTypeImage                                                    ? 8
                 : in.op == OpTypeVector || in.op == OpTypeArray || in.op == OpTypePointer ? 3
                 : in.op == OpTypeInt || in.op == OpTypeFloat                            ? 2
                                                                                         : 1);
      m.types[in[0]] = Type{in.op, {in.operands.begin() + 1, in.operands.end()}};
      break;
    case OpConstant:
    case OpSpecConstant:
      m.constants[in[1]] = in[2];
      break;
    case OpConstantComposite:
    case OpSpecConstantComposite:
      m.composites[in[1]] = {in.operands.begin() + 2, in.operands.end()};
      break;
    case OpVariable:
      m.variables.push_back({in[1], in[0], in[2]});
      break;
    case OpDecorate: {
      Decorations& d = m.decorations[in[0]];
      switch (in[1]) {
        case SpecId: d.spec_id = in[2]; break;
        case Block: d.block = true; break;
        case BufferBlock: d.buffer_block = true; break;
        case ArrayStride: d.array_stride = in[2]; break;
        case BuiltIn: d.builtin = in[2]; break;
        case Binding: d.binding = in[2]; break;
        case DescriptorSet: d.set = in[2]; break;
      }
      break;
    }
    case OpMemberDecorate:
      if (in[2] == Offset) m.member_offsets[in[0]][in[1]] = in[3];
      break;
  }
}

Module parse(std::span<const uint32_t> spirv, std::string_view name) {
  Module m;
  m.shader = "shader '" + std::string(name) + "'";
  if (spirv.size() < kHeaderWords || spirv[0] != kMagic)
    m.error("not SPIR-V (" + std::to_string(spirv.size()) + " words, no SPIR-V magic number)");
  for (size_t at = kHeaderWords; at < spirv.size();) {
    const uint32_t words = spirv[at] >> 16;
    if (words == 0) m.error("instruction at word " + std::to_string(at) + " has length 0");
    if (at + words > spirv.size())
      m.error("instruction at word " + std::to_string(at) + " runs past the end of the module");
    record(Instruction{spirv[at] & 0xFFFFu, spirv.subspan(at + 1, words - 1), m, at}, m);
    at += words;
  }
  return m;
}

// SPIR-V Dim and Image Format enumerants of the texel buffers the runtime binds.
constexpr uint32_t kDimBuffer = 5;
constexpr uint32_t kImageSampledStorage = 2;  // OpTypeImage "Sampled" 2: read and written without a sampler
constexpr uint32_t kImageFormatRgba32f = 1, kImageFormatR32f = 3;

// A UniformConstant variable's binding: storage texel buffers only.
BindingDesc texel_binding(const Module& m, const Variable& v, const std::string& where) {
  const Type& image = m.type(m.pointee(v));
  if (image.op == OpTypeSampledImage) m.error(where + " is a sampler; the runtime binds storage texel buffers only");
  if (image.op != OpTypeImage) m.error(where + " is an array of images; the runtime binds single buffers");
  // Operands after the result id: sampled type, Dim, Depth, Arrayed, MS, Sampled, Image Format.
  if (image.operands[1] != kDimBuffer || image.operands[5] != kImageSampledStorage)
    m.error(where + " is an image; the runtime binds storage texel buffers (imageBuffer) only");
  switch (image.operands[6]) {
    case kImageFormatRgba32f: return {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32G32B32A32_SFLOAT};
    case kImageFormatR32f: return {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32_SFLOAT};
  }
  m.error(where + " is a texel buffer of SPIR-V image format " + std::to_string(image.operands[6]) +
          "; the runtime binds r32f and rgba32f");
}

std::vector<BindingDesc> bindings_of(const Module& m) {
  std::map<uint32_t, BindingDesc> bindings;
  for (const Variable& v : m.variables) {
    const Decorations& d = m.decorations_of(v.id);
    const bool texel = v.storage_class == UniformConstant && d.binding;
    if (!texel && v.storage_class != Uniform && v.storage_class != StorageBuffer) continue;
    const std::string where = "binding " + (d.binding ? std::to_string(*d.binding) : std::string("?"));
    BindingDesc binding;
    if (texel) {
      binding = texel_binding(m, v, where);
    } else {
      const uint32_t block = m.pointee(v);
      if (m.type(block).op != OpTypeStruct) m.error(where + " is an array of buffers; the runtime binds single buffers");
      if (v.storage_class == Uniform && !m.decorations_of(block).buffer_block)
        m.error(where + " is a uniform buffer; the runtime binds storage buffers only");
      if (!d.binding) m.error("a storage buffer has no Binding decoration");
    }
    if (d.set.value_or(0) != 0)
      m.error(where + " is in descriptor set " + std::to_string(*d.set) + "; the runtime binds set 0 only");
    if (!bindings.emplace(*d.binding, binding).second) m.error(where + " is declared twice");
  }
  const uint32_t count = static_cast<uint32_t>(bindings.size());
  if (count > 0 && bindings.rbegin()->first != count - 1)
    m.error("bindings leave a gap: " + std::to_string(count) + " bindings up to binding " +
            std::to_string(bindings.rbegin()->first) + "; the runtime binds 0..N-1");
  std::vector<BindingDesc> out;
  for (const auto& [index, binding] : bindings) out.push_back(binding);
  return out;
}

uint32_t push_constant_bytes(const Module& m) {
  std::optional<uint32_t> bytes;
  for (const Variable& v : m.variables) {
    if (v.storage_class != PushConstant) continue;
    if (bytes) m.error("declares more than one push-constant block");
    bytes = m.size_of(m.pointee(v));
  }
  return bytes.value_or(0);
}

// LocalSize literals, overridden by LocalSizeId constants and then by a
// WorkgroupSize built-in, as the specification orders them.
void read_local_size(const Module& m, ShaderInterface& out) {
  if (m.local_size) out.local_size = *m.local_size;
  auto from_constants = [&](const std::vector<uint32_t>& ids) {
    for (size_t i = 0; i < 3 && i < ids.size(); ++i) {
      out.local_size[i] = m.constant(ids[i]);
      out.local_size_spec_ids[i] = m.decorations_of(ids[i]).spec_id;
    }
  };
  if (m.local_size_ids) from_constants({m.local_size_ids->begin(), m.local_size_ids->end()});
  for (const auto& [id, constituents] : m.composites) {
    if (m.decorations_of(id).builtin == kBuiltInWorkgroupSize) from_constants(constituents);
  }
}

}  // namespace

bool ShaderInterface::has_capability(uint32_t capability) const {
  return std::find(capabilities.begin(), capabilities.end(), capability) != capabilities.end();
}

ShaderInterface reflect_spirv(std::span<const uint32_t> spirv, std::string_view name) {
  const Module m = parse(spirv, name);
  ShaderInterface out;
  out.bindings = bindings_of(m);
  out.push_constant_bytes = push_constant_bytes(m);
  read_local_size(m, out);
  out.capabilities = m.capabilities;
  return out;
}

}  // namespace kpe::vk
