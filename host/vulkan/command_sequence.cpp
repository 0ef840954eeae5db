#include "host/vulkan/command_sequence.h"

#include <string>
#include <vector>

#include "host/vulkan/context.h"
#include "host/vulkan/descriptor_arena.h"
#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

enum class Phase { Empty, Recording, Recorded, Submitted };

struct Access {
  VkPipelineStageFlags stage;
  VkAccessFlags access;
};

constexpr Access kComputeWrite{VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT};
constexpr Access kComputeUse{VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                             VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT};
constexpr Access kTransferWrite{VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT};
constexpr Access kTransferUse{VK_PIPELINE_STAGE_TRANSFER_BIT,
                              VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT};
constexpr Access kAnyWrite{VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT};
constexpr Access kHostRead{VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT};

void record_barrier(VkCommandBuffer commands, Access from, Access to) {
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = from.access;
  barrier.dstAccessMask = to.access;
  vkCmdPipelineBarrier(commands, from.stage, to.stage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

VkCommandBuffer allocate_command_buffer(const Context& context) {
  VkCommandBufferAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  info.commandPool = context.command_pool();
  info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  info.commandBufferCount = 1;
  VkCommandBuffer commands = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(context.device(), &info, &commands), "vkAllocateCommandBuffers");
  return commands;
}

UniqueFence create_fence(VkDevice device) {
  VkFenceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  VkFence fence = VK_NULL_HANDLE;
  check(vkCreateFence(device, &info, nullptr, &fence), "vkCreateFence");
  return UniqueFence(device, fence);
}

UniqueQueryPool create_timestamp_pool(VkDevice device, uint32_t count) {
  VkQueryPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = count;
  VkQueryPool pool = VK_NULL_HANDLE;
  check(vkCreateQueryPool(device, &info, nullptr, &pool), "vkCreateQueryPool");
  return UniqueQueryPool(device, pool);
}

std::string dispatch_text(uint32_t x, uint32_t y, uint32_t z) {
  return std::to_string(x) + " x " + std::to_string(y) + " x " + std::to_string(z);
}

std::string binding_name(uint32_t index, const Pipeline& pipeline) {
  return "binding " + std::to_string(index) + " of '" + pipeline.name() + "'";
}

VkDescriptorBufferInfo resolve_binding(const BufferBinding& binding, uint32_t index,
                                       const Pipeline& pipeline, const DeviceInfo& info) {
  std::string where = binding_name(index, pipeline);
  VkDeviceSize size = binding.buffer->size();
  if (binding.offset >= size) {
    fail(where + ": offset " + std::to_string(binding.offset) + " is past the " +
         format_bytes(size) + " buffer");
  }
  VkDeviceSize range = binding.range == VK_WHOLE_SIZE ? size - binding.offset : binding.range;
  // A texel binding's limits are create_texel_view()'s.
  const bool storage = pipeline.bindings()[index].type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  if (storage && range > info.max_storage_buffer_range) {
    fail(where + ": " + format_bytes(range) + " exceeds the device's " +
         format_bytes(info.max_storage_buffer_range) +
         " limit for one storage binding (maxStorageBufferRange); bind it in parts");
  }
  if (range == 0 || range > size - binding.offset) {
    fail(where + ": " + format_bytes(range) + " from offset " + std::to_string(binding.offset) +
         " does not fit the " + format_bytes(size) + " buffer");
  }
  if (storage && binding.offset % info.min_storage_buffer_offset_alignment != 0) {
    fail(where + ": offset " + std::to_string(binding.offset) + " is not a multiple of " +
         std::to_string(info.min_storage_buffer_offset_alignment) +
         " (minStorageBufferOffsetAlignment)");
  }
  return {binding.buffer->handle(), binding.offset, range};
}

uint32_t texel_bytes(VkFormat format) { return format == VK_FORMAT_R32G32B32A32_SFLOAT ? 16 : 4; }

// The view a storage texel binding reads `range` through, checked against
// the device's texel-buffer limits.
UniqueBufferView create_texel_view(const VkDescriptorBufferInfo& range, VkFormat format, uint32_t index,
                                   const Pipeline& pipeline, const DeviceInfo& info, VkDevice device) {
  std::string where = binding_name(index, pipeline);
  const uint32_t texel = texel_bytes(format);
  if (range.range % texel != 0) {
    fail(where + ": " + format_bytes(range.range) + " is not a whole number of " + std::to_string(texel) +
         "-byte texels");
  }
  if (range.range / texel > info.max_texel_buffer_elements) {
    fail(where + ": " + std::to_string(range.range / texel) + " texels exceed the device's " +
         std::to_string(info.max_texel_buffer_elements) + " (maxTexelBufferElements); bind it in parts");
  }
  if (range.offset % info.min_texel_buffer_offset_alignment != 0) {
    fail(where + ": offset " + std::to_string(range.offset) + " is not a multiple of " +
         std::to_string(info.min_texel_buffer_offset_alignment) + " (minTexelBufferOffsetAlignment)");
  }
  VkBufferViewCreateInfo view_info{};
  view_info.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
  view_info.buffer = range.buffer;
  view_info.format = format;
  view_info.offset = range.offset;
  view_info.range = range.range;
  VkBufferView view = VK_NULL_HANDLE;
  check(vkCreateBufferView(device, &view_info, nullptr, &view), "vkCreateBufferView", where);
  return UniqueBufferView(device, view);
}

}  // namespace

struct CommandSequence::State {
  State(Context& context, uint32_t max_timestamps)
      : context(&context),
        fence(create_fence(context.device())),
        max_timestamps(context.timestamps_supported() ? max_timestamps : 0),
        descriptors(context.device()) {
    if (this->max_timestamps > 0) {
      queries = create_timestamp_pool(context.device(), this->max_timestamps);
    }
    // Last: the one resource without an owner if a later step threw.
    commands = allocate_command_buffer(context);
  }
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  ~State() {
    // The command buffer and sets may not be freed while the GPU runs them.
    VkFence pending = fence.get();
    if (phase == Phase::Submitted) {
      vkWaitForFences(context->device(), 1, &pending, VK_TRUE, UINT64_MAX);
    }
    vkFreeCommandBuffers(context->device(), context->command_pool(), 1, &commands);
  }

  Context* context;
  VkCommandBuffer commands = VK_NULL_HANDLE;
  UniqueFence fence;
  UniqueQueryPool queries;
  uint32_t max_timestamps;
  uint32_t timestamps_written = 0;
  std::vector<uint64_t> timestamps;  // of the last finished submission
  DescriptorArena descriptors;
  std::vector<UniqueBufferView> views;  // of this recording's texel bindings
  Phase phase = Phase::Empty;
  const Pipeline* pipeline = nullptr;
  bool buffers_bound = false;
  bool constants_pushed = false;
};

CommandSequence::CommandSequence(Context& context, uint32_t max_timestamps)
    : state_(std::make_unique<State>(context, max_timestamps)) {}
CommandSequence::CommandSequence(CommandSequence&&) noexcept = default;
CommandSequence& CommandSequence::operator=(CommandSequence&&) noexcept = default;
CommandSequence::~CommandSequence() = default;

CommandSequence::State& CommandSequence::recording(const char* command) {
  if (state_->phase != Phase::Recording) {
    fail(std::string("command sequence: ") + command + " outside a recording (call begin() first)");
  }
  return *state_;
}

void CommandSequence::begin() {
  wait();
  State& s = *state_;
  check(vkResetCommandBuffer(s.commands, 0), "vkResetCommandBuffer");
  s.descriptors.reset();
  s.views.clear();
  VkCommandBufferBeginInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  check(vkBeginCommandBuffer(s.commands, &info), "vkBeginCommandBuffer");
  if (s.max_timestamps > 0) vkCmdResetQueryPool(s.commands, s.queries.get(), 0, s.max_timestamps);
  s.timestamps_written = 0;
  s.timestamps.clear();
  s.pipeline = nullptr;
  s.phase = Phase::Recording;
}

void CommandSequence::bind_pipeline(const Pipeline& pipeline) {
  State& s = recording("bind_pipeline");
  vkCmdBindPipeline(s.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
  s.pipeline = &pipeline;
  s.buffers_bound = false;
  s.constants_pushed = false;
}

void CommandSequence::bind_buffers(std::initializer_list<BufferBinding> bindings) {
  bind_buffers(std::span<const BufferBinding>(bindings.begin(), bindings.size()));
}

void CommandSequence::bind_buffers(std::span<const BufferBinding> bindings) {
  State& s = recording("bind_buffers");
  if (s.pipeline == nullptr) fail("command sequence: bind_buffers before bind_pipeline");
  const Pipeline& pipeline = *s.pipeline;
  if (bindings.size() != pipeline.bindings().size()) {
    fail("pipeline '" + pipeline.name() + "' takes " + std::to_string(pipeline.bindings().size()) +
         " buffers, " + std::to_string(bindings.size()) + " given");
  }
  std::vector<VkDescriptorBufferInfo> infos;
  for (uint32_t i = 0; i < bindings.size(); ++i) {
    infos.push_back(resolve_binding(bindings[i], i, pipeline, s.context->info()));
  }
  VkDescriptorSet set = VK_NULL_HANDLE;
  if (!pipeline.uses_push_descriptors()) set = s.descriptors.allocate(pipeline.set_layout());
  std::vector<VkWriteDescriptorSet> writes;
  std::vector<VkBufferView> views(infos.size(), VK_NULL_HANDLE);
  for (uint32_t i = 0; i < infos.size(); ++i) {
    const BindingDesc& desc = pipeline.bindings()[i];
    VkWriteDescriptorSet write{};
    write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    write.dstSet = set;
    write.dstBinding = i;
    write.descriptorCount = 1;
    write.descriptorType = desc.type;
    if (desc.type == VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER) {
      s.views.push_back(create_texel_view(infos[i], desc.texel_format, i, pipeline, s.context->info(),
                                          s.context->device()));
      views[i] = s.views.back().get();
      write.pTexelBufferView = &views[i];
    } else {
      write.pBufferInfo = &infos[i];
    }
    writes.push_back(write);
  }
  uint32_t count = static_cast<uint32_t>(writes.size());
  if (pipeline.uses_push_descriptors()) {
    s.context->push_descriptor_set()(s.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(),
                                     0, count, writes.data());
  } else {
    vkUpdateDescriptorSets(s.context->device(), count, writes.data(), 0, nullptr);
    vkCmdBindDescriptorSets(s.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0, 1,
                            &set, 0, nullptr);
  }
  s.buffers_bound = true;
}

void CommandSequence::push_constants(const void* data, uint32_t bytes) {
  State& s = recording("push_constants");
  if (s.pipeline == nullptr) fail("command sequence: push_constants before bind_pipeline");
  if (bytes != s.pipeline->push_constant_bytes()) {
    fail("pipeline '" + s.pipeline->name() + "' takes " +
         std::to_string(s.pipeline->push_constant_bytes()) + " bytes of push constants, " +
         std::to_string(bytes) + " given");
  }
  vkCmdPushConstants(s.commands, s.pipeline->layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, bytes, data);
  s.constants_pushed = true;
}

void CommandSequence::require_ready_to_dispatch() const {
  const State& s = *state_;
  if (s.pipeline == nullptr) fail("command sequence: dispatch before bind_pipeline");
  std::string name = "'" + s.pipeline->name() + "'";
  if (!s.pipeline->bindings().empty() && !s.buffers_bound) {
    fail("dispatch of " + name + " before bind_buffers");
  }
  if (s.pipeline->push_constant_bytes() > 0 && !s.constants_pushed) {
    fail("dispatch of " + name + " before push_constants");
  }
}

void CommandSequence::dispatch(uint32_t groups_x, uint32_t groups_y, uint32_t groups_z) {
  State& s = recording("dispatch");
  require_ready_to_dispatch();
  const std::array<uint32_t, 3>& limit = s.context->info().max_workgroup_count;
  if (groups_x > limit[0] || groups_y > limit[1] || groups_z > limit[2]) {
    fail("dispatch of " + dispatch_text(groups_x, groups_y, groups_z) + " workgroups for '" +
         s.pipeline->name() + "' exceeds the device limit of " +
         dispatch_text(limit[0], limit[1], limit[2]) + " (maxComputeWorkGroupCount)");
  }
  vkCmdDispatch(s.commands, groups_x, groups_y, groups_z);
}

void CommandSequence::barrier(Barrier kind) {
  State& s = recording("barrier");
  switch (kind) {
    case Barrier::ComputeToCompute:
      return record_barrier(s.commands, kComputeWrite, kComputeUse);
    case Barrier::ComputeToTransfer:
      return record_barrier(s.commands, kComputeWrite, kTransferUse);
    case Barrier::TransferToCompute:
      return record_barrier(s.commands, kTransferWrite, kComputeUse);
    case Barrier::TransferToTransfer:
      return record_barrier(s.commands, kTransferWrite, kTransferUse);
  }
}

void CommandSequence::copy(const Buffer& source, Buffer& destination, VkDeviceSize bytes,
                           VkDeviceSize source_offset, VkDeviceSize destination_offset) {
  State& s = recording("copy");
  bool source_fits = source_offset <= source.size() && bytes <= source.size() - source_offset;
  bool destination_fits =
      destination_offset <= destination.size() && bytes <= destination.size() - destination_offset;
  if (!source_fits || !destination_fits) {
    fail("copy of " + format_bytes(bytes) + " from offset " + std::to_string(source_offset) +
         " of a " + format_bytes(source.size()) + " buffer to offset " +
         std::to_string(destination_offset) + " of a " + format_bytes(destination.size()) +
         " buffer overruns one of them");
  }
  if (bytes == 0) return;  // Vulkan forbids empty copy regions
  VkBufferCopy region{source_offset, destination_offset, bytes};
  vkCmdCopyBuffer(s.commands, source.handle(), destination.handle(), 1, &region);
}

uint32_t CommandSequence::write_timestamp() {
  State& s = recording("write_timestamp");
  if (!s.context->timestamps_supported()) fail("the device's compute queue has no timestamps");
  if (s.timestamps_written == s.max_timestamps) {
    fail("command sequence: more than " + std::to_string(s.max_timestamps) +
         " timestamps in one recording (raise max_timestamps)");
  }
  vkCmdWriteTimestamp(s.commands, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries.get(),
                      s.timestamps_written);
  return s.timestamps_written++;
}

void CommandSequence::submit() {
  State& s = *state_;
  if (s.phase == Phase::Empty) fail("command sequence: submit() before begin()");
  if (s.phase == Phase::Submitted) fail("command sequence: submitted again before wait()");
  if (s.phase == Phase::Recording) {
    // Fences order execution only; host reads need this to see the writes.
    record_barrier(s.commands, kAnyWrite, kHostRead);
    check(vkEndCommandBuffer(s.commands), "vkEndCommandBuffer");
    s.phase = Phase::Recorded;
  }
  VkFence fence = s.fence.get();
  check(vkResetFences(s.context->device(), 1, &fence), "vkResetFences");
  VkSubmitInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  info.commandBufferCount = 1;
  info.pCommandBuffers = &s.commands;
  check(vkQueueSubmit(s.context->queue(), 1, &info, fence), "vkQueueSubmit");
  s.phase = Phase::Submitted;
}

void CommandSequence::wait() {
  State& s = *state_;
  if (s.phase != Phase::Submitted) return;
  VkDevice device = s.context->device();
  VkFence fence = s.fence.get();
  check(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  s.phase = Phase::Recorded;
  s.timestamps.assign(s.timestamps_written, 0);
  if (s.timestamps_written == 0) return;
  check(vkGetQueryPoolResults(device, s.queries.get(), 0, s.timestamps_written,
                              s.timestamps.size() * sizeof(uint64_t), s.timestamps.data(),
                              sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults");
}

bool CommandSequence::running() const {
  const State& s = *state_;
  if (s.phase != Phase::Submitted) return false;
  VkResult status = vkGetFenceStatus(s.context->device(), s.fence.get());
  if (status == VK_NOT_READY) return true;
  check(status, "vkGetFenceStatus");
  return false;
}

double CommandSequence::elapsed_seconds(uint32_t from, uint32_t to) const {
  const State& s = *state_;
  if (from >= s.timestamps.size() || to >= s.timestamps.size()) {
    fail("command sequence: timestamps " + std::to_string(from) + " and " + std::to_string(to) +
         " are not both results of the last finished submission");
  }
  uint32_t bits = s.context->info().timestamp_valid_bits;
  uint64_t mask = bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1;
  uint64_t ticks = (s.timestamps[to] - s.timestamps[from]) & mask;
  return static_cast<double>(ticks) * s.context->info().timestamp_period_ns * 1e-9;
}

}  // namespace kpe::vk
