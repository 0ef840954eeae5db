#include "host/extract/vulkan_extractor.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "engine/base/error.h"
#include "kpe_kp_shaders.h"

namespace kpe {
namespace {

using Clock = std::chrono::steady_clock;

constexpr uint32_t kLocalSize = 64;
constexpr int64_t kJointBytesPerFrame = kNumJoints * 3 * sizeof(float);
// Large dispatches amortise submission; beyond this the two slots' buffers
// would hold more memory than overlapping needs.
constexpr int64_t kDefaultMaxFrames = 131072;

struct Params {
  uint32_t frame_count;
  float threshold;
};

struct Kernel {
  std::string name;
  std::span<const uint32_t> spirv;
};

Kernel kernel_for(Profile profile, bool store_int64) {
  if (profile == Profile::paper)
    return store_int64 ? Kernel{"kp_extract_paper_int64", shaders::kp_extract_paper_int64()}
                       : Kernel{"kp_extract_paper_int32", shaders::kp_extract_paper_int32()};
  return store_int64 ? Kernel{"kp_extract_official_int64", shaders::kp_extract_official_int64()}
                     : Kernel{"kp_extract_official_int32", shaders::kp_extract_official_int32()};
}

// The largest dispatch the device accepts: every binding within
// maxStorageBufferRange and the workgroup count within its limit. Inputs
// carry at most two halo frames per dispatch.
int64_t device_frame_limit(const vk::Context& context, bool indicators) {
  const int64_t range = static_cast<int64_t>(context.max_binding_bytes());
  int64_t frames = std::min<int64_t>(range / kJointBytesPerFrame - 2, range / kNumPhrases);
  if (indicators) frames = std::min<int64_t>(frames, range / (kNumPhrases * sizeof(float)));
  frames = std::min<int64_t>(frames, static_cast<int64_t>(context.info().max_workgroup_count[0]) * kLocalSize);
  return std::min<int64_t>(frames, static_cast<int64_t>(UINT32_MAX) / kNumPhrases);
}

// The bytes of `words` available masks: 0xFF in each byte of an available column.
std::vector<uint32_t> availability_words(const std::vector<uint8_t>& available) {
  std::vector<uint32_t> words(kNumPhrases / 4, 0);
  for (int c = 0; c < kNumPhrases; ++c)
    if (available.empty() || available[c]) words[c / 4] |= 0xFFu << (8 * (c % 4));
  return words;
}

// Host access to a buffer: directly where it is mapped (unified memory),
// else through a host copy and a staged transfer.
template <typename Fill>
void fill_buffer(vk::Context& context, vk::Buffer& buffer, size_t bytes, Fill&& fill) {
  if (std::byte* mapped = buffer.mapped()) {
    fill(mapped);
    return;
  }
  std::vector<std::byte> host(bytes);
  fill(host.data());
  context.upload(buffer, host.data(), bytes);
}

void read_buffer(vk::Context& context, const vk::Buffer& buffer, void* dst, size_t bytes) {
  if (const std::byte* mapped = buffer.mapped())
    std::memcpy(dst, mapped, bytes);
  else
    context.download(buffer, dst, bytes);
}

}  // namespace

struct VulkanExtractor::Slot {
  explicit Slot(vk::Context& context) : sequence(context, 2) {}
  vk::Buffer joints, frame_info, kp, indicators;
  vk::CommandSequence sequence;
  uint32_t start = 0, end = 0;  // timestamp indices
  const Dispatch* pending = nullptr;
  bool timed = false;
};

VulkanExtractor::VulkanExtractor(vk::Context& context, ExtractSettings settings,
                                 int64_t max_frames_per_dispatch, ClassStore store)
    : context_(context),
      settings_(std::move(settings)),
      store_int64_(store == ClassStore::best && context.info().shader_int64) {
  check_settings(settings_);
  const int64_t limit = device_frame_limit(context_, true);
  max_frames_ = std::min(limit, max_frames_per_dispatch > 0 ? max_frames_per_dispatch : kDefaultMaxFrames);
  if (max_frames_ < 1) throw Error("vulkan: device limits leave no room for a dispatch");
  const std::vector<uint32_t> words = availability_words(settings_.available);
  available_ = context_.create_buffer(words.size() * sizeof(uint32_t));
  context_.upload(available_, words.data(), words.size() * sizeof(uint32_t));
  for (auto& slot : slots_) slot = std::make_unique<Slot>(context_);
}

std::unique_ptr<VulkanExtractor> VulkanExtractor::open(const std::string& device_spec,
                                                       ExtractSettings settings) {
  std::unique_ptr<vk::Context> context = vk::Context::create(device_spec);
  auto extractor = std::make_unique<VulkanExtractor>(*context, std::move(settings));
  extractor->owned_context_ = std::move(context);
  return extractor;
}

VulkanExtractor::~VulkanExtractor() {
  for (auto& slot : slots_) slot.reset();  // before the context they belong to
}

std::string VulkanExtractor::device_name() const {
  return "vulkan:" + std::to_string(context_.info().index) + " (" + context_.info().name + ")";
}

void VulkanExtractor::extract(const MotionView& view, KpOutput out) {
  check_extractable(view);
  times_ = {};
  // A dispatch left over from an extract() that threw is waited for and dropped.
  for (auto& slot : slots_) {
    if (slot->pending) slot->sequence.wait();
    slot->pending = nullptr;
  }
  const bool indicators = out.indicators != nullptr;
  std::vector<int64_t> offsets(view.offsets.begin(), view.offsets.end());
  for (int64_t& o : offsets) o -= view.offsets.front();
  const std::vector<Dispatch> dispatches = plan_dispatches(offsets, max_frames_);
  for (size_t k = 0; k < dispatches.size(); ++k) {
    Slot& slot = *slots_[k % 2];
    collect(slot, out, indicators);
    submit(slot, dispatches[k], view, indicators);
  }
  for (size_t k = dispatches.size(); k < dispatches.size() + 2; ++k) collect(*slots_[k % 2], out, indicators);
  times_.dispatches = static_cast<int64_t>(dispatches.size());
}

void VulkanExtractor::submit(Slot& slot, const Dispatch& d, const MotionView& view, bool indicators) {
  const auto t0 = Clock::now();
  const size_t joint_bytes = d.in_frames * kJointBytesPerFrame;
  const size_t info_bytes = d.frame_info.size() * sizeof(uint32_t);
  const size_t kp_bytes = d.out_frames * kNumPhrases;
  // Buffers grow to the largest dispatch seen, in whole MiB to avoid churn.
  auto ensure = [&](vk::Buffer& b, size_t bytes) {
    if (b.size() < bytes) b = context_.create_buffer((bytes + (1u << 20) - 1) & ~size_t{(1u << 20) - 1});
  };
  ensure(slot.joints, joint_bytes);
  ensure(slot.frame_info, info_bytes);
  ensure(slot.kp, kp_bytes);
  // Binding 4 must be a valid buffer even when the kernel does not write it.
  ensure(slot.indicators, indicators ? kp_bytes * sizeof(float) : sizeof(float));
  fill_buffer(context_, slot.joints, joint_bytes, [&](std::byte* dst) {
    for (const InputRange& r : d.inputs) {
      std::memcpy(dst, view.joints + r.first * kNumJoints * 3, r.count * kJointBytesPerFrame);
      dst += r.count * kJointBytesPerFrame;
    }
  });
  fill_buffer(context_, slot.frame_info, info_bytes,
              [&](std::byte* dst) { std::memcpy(dst, d.frame_info.data(), info_bytes); });
  times_.upload_seconds += std::chrono::duration<double>(Clock::now() - t0).count();

  const Kernel kernel = kernel_for(settings_.profile, store_int64_);
  const vk::Pipeline& pipeline =
      context_.pipeline({kernel.name, kernel.spirv, 5, sizeof(Params), {{0, kLocalSize}, {1, indicators}}});
  const Params params{static_cast<uint32_t>(d.out_frames), static_cast<float>(settings_.threshold)};
  vk::CommandSequence& seq = slot.sequence;
  seq.begin();
  seq.bind_pipeline(pipeline);
  seq.bind_buffers({{slot.joints, 0, joint_bytes},
                    {slot.frame_info, 0, info_bytes},
                    {available_},
                    {slot.kp, 0, kp_bytes},
                    {slot.indicators, 0, indicators ? kp_bytes * sizeof(float) : sizeof(float)}});
  seq.push_constants(params);
  slot.timed = context_.timestamps_supported();
  if (slot.timed) slot.start = seq.write_timestamp();
  seq.dispatch(static_cast<uint32_t>((d.out_frames + kLocalSize - 1) / kLocalSize));
  if (slot.timed) slot.end = seq.write_timestamp();
  seq.submit();
  slot.pending = &d;
}

void VulkanExtractor::collect(Slot& slot, KpOutput out, bool indicators) {
  if (!slot.pending) return;
  slot.sequence.wait();
  const Dispatch& d = *slot.pending;
  slot.pending = nullptr;
  if (slot.timed) times_.kernel_seconds += slot.sequence.elapsed_seconds(slot.start, slot.end);
  const auto t0 = Clock::now();
  read_buffer(context_, slot.kp, out.kp + d.out_first * kNumPhrases, d.out_frames * kNumPhrases);
  if (indicators)
    read_buffer(context_, slot.indicators, out.indicators + d.out_first * kNumPhrases,
                d.out_frames * kNumPhrases * sizeof(float));
  times_.download_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace kpe
