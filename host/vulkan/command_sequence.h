// A recorded list of GPU work with its own command buffer, fence and
// timestamp queries, so several sequences can be in flight at once (double or
// triple buffering). Typical use:
//
//   CommandSequence seq(context);
//   seq.begin();
//   seq.bind_pipeline(pipeline);
//   seq.bind_buffers({x, y});
//   seq.push_constants(params);
//   uint32_t start = seq.write_timestamp();
//   seq.dispatch(groups);
//   uint32_t end = seq.write_timestamp();
//   seq.submit();
//   seq.wait();
//   double kernel_seconds = seq.elapsed_seconds(start, end);
//
// Commands of one sequence run in order only where a barrier() says so; work
// in different sequences is unordered unless the later one starts with a
// barrier. After wait(), the host sees everything the sequence wrote.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>

#include "host/vulkan/buffer.h"
#include "host/vulkan/pipeline.h"

namespace kpe::vk {

class Context;

// Makes the first kind of access finish and its writes visible before the
// second kind starts.
enum class Barrier {
  ComputeToCompute,
  ComputeToTransfer,
  TransferToCompute,
  TransferToTransfer,
};

// One storage binding: `range` bytes of `buffer` from `offset` (the rest of
// the buffer by default).
struct BufferBinding {
  BufferBinding(const Buffer& buffer, VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE)
      : buffer(&buffer), offset(offset), range(range) {}

  const Buffer* buffer;
  VkDeviceSize offset;
  VkDeviceSize range;
};

class CommandSequence {
 public:
  // `max_timestamps`: how many write_timestamp() calls one recording may make.
  explicit CommandSequence(Context& context, uint32_t max_timestamps = 32);
  CommandSequence(CommandSequence&&) noexcept;
  CommandSequence& operator=(CommandSequence&&) noexcept;
  ~CommandSequence();  // waits for a submission still running

  // Starts a new recording, waiting first if the last submission still runs.
  void begin();

  void bind_pipeline(const Pipeline& pipeline);
  // Exactly pipeline.bindings().size() buffers, for bindings 0..N-1; a storage
  // texel binding gets a view of its range in the binding's texel format,
  // kept until the next begin(). Throws when a range exceeds the buffer or
  // the device's limits for its kind of binding.
  void bind_buffers(std::span<const BufferBinding> bindings);
  void bind_buffers(std::initializer_list<BufferBinding> bindings);
  // Exactly pipeline.push_constant_bytes() bytes.
  void push_constants(const void* data, uint32_t bytes);
  template <typename T>
  void push_constants(const T& value) {
    push_constants(&value, sizeof(T));
  }
  // Throws when a count exceeds maxComputeWorkGroupCount.
  void dispatch(uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1);
  void barrier(Barrier kind);
  void copy(const Buffer& source, Buffer& destination, VkDeviceSize bytes,
            VkDeviceSize source_offset = 0, VkDeviceSize destination_offset = 0);
  // Records a timestamp once all earlier commands finished; returns its
  // index for elapsed_seconds(). Throws without timestamp support.
  uint32_t write_timestamp();

  // Ends the recording if needed and submits it; a finished recording may be
  // submitted again.
  void submit();
  void wait();
  // Submitted and not finished; does not block.
  bool running() const;

  // GPU time between two timestamps of the last finished submission.
  double elapsed_seconds(uint32_t from, uint32_t to) const;

 private:
  struct State;
  State& recording(const char* command);
  void require_ready_to_dispatch() const;

  std::unique_ptr<State> state_;
};

}  // namespace kpe::vk
