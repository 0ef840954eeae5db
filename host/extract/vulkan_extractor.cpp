#include "host/extract/vulkan_extractor.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "engine/base/error.h"
#include "host/vulkan/buffer_growth.h"
#include "host/vulkan/dispatch_limits.h"
#include "host/vulkan/host_access.h"
#include "host/vulkan/tensor_view.h"
#include "kpe_kp_shaders.h"
#include "shaders/kp/kp_extract_layout.h"

namespace kpe {
namespace {

using Clock = std::chrono::steady_clock;
using vk::ElementType;

constexpr uint32_t kLocalSize = KP_LOCAL_SIZE;
constexpr int64_t kJointBytesPerFrame = kNumJoints * 3 * sizeof(float);
// Large dispatches amortise submission; beyond this the two slots' buffers
// would hold more memory than overlapping needs.
constexpr int64_t kDefaultMaxFrames = 131072;

struct Params {
  uint32_t frame_count;
  float threshold;
};

vk::Kernel extraction_kernel(Profile profile, VulkanExtractor::ClassStore store, const vk::DeviceInfo& device) {
  const bool paper = profile == Profile::paper;
  const std::string name = paper ? "kp_extract_paper" : "kp_extract_official";
  std::vector<vk::KernelVariant> variants;
  if (store == VulkanExtractor::ClassStore::best) {
    variants.push_back({name + "_int64",
                        paper ? shaders::kp::kp_extract_paper_int64() : shaders::kp::kp_extract_official_int64(),
                        {.features = {.shader_int64 = true}}});
  }
  variants.push_back({name + "_int32",
                      paper ? shaders::kp::kp_extract_paper_int32() : shaders::kp::kp_extract_official_int32(),
                      {}});
  return vk::Kernel(name, std::move(variants), device, sizeof(Params));
}

// The largest dispatch the device accepts, by the kernel's bindings: joints
// (with at most two halo frames), frame info, classes, indicators.
int64_t device_frame_limit(const vk::DeviceInfo& device) {
  const vk::BindingFootprint bindings[] = {
      {kJointBytesPerFrame, sizeof(float), 2},
      {sizeof(uint32_t), sizeof(uint32_t)},
      {kNumPhrases, sizeof(uint32_t)},
      {kNumPhrases * sizeof(float), sizeof(float)},
  };
  return vk::max_items_per_dispatch(device, bindings, kLocalSize);
}

// The bytes of `words` available masks: 0xFF in each byte of an available column.
std::vector<uint32_t> availability_words(const std::vector<uint8_t>& available) {
  std::vector<uint32_t> words(kNumPhrases / 4, 0);
  for (int c = 0; c < kNumPhrases; ++c)
    if (available.empty() || available[c]) words[c / 4] |= 0xFFu << (8 * (c % 4));
  return words;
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
      kernel_(extraction_kernel(settings_.profile, store, context.info())) {
  check_settings(settings_);
  const int64_t limit = device_frame_limit(context_.info());
  max_frames_ = std::min(limit, max_frames_per_dispatch > 0 ? max_frames_per_dispatch : kDefaultMaxFrames);
  if (max_frames_ < 1) throw DeviceError("vulkan: device limits leave no room for a dispatch");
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
  const vk::TensorView joints{&slot.joints, 0, {d.in_frames, kNumJoints, 3}, ElementType::float32};
  const vk::TensorView frame_info{&slot.frame_info, 0, {d.out_frames}, ElementType::uint32};
  const vk::TensorView available{&available_, 0, {kNumPhrases / 4}, ElementType::uint32};
  const vk::TensorView kp{&slot.kp, 0, {d.out_frames, kNumPhrases}, ElementType::int8};
  // Binding 4 must be a valid buffer even when the kernel does not write it.
  const vk::TensorView values{&slot.indicators, 0, {indicators ? d.out_frames * kNumPhrases : 1},
                              ElementType::float32};
  vk::grow_to_fit(context_, slot.joints, joints.bytes());
  vk::grow_to_fit(context_, slot.frame_info, frame_info.bytes());
  vk::grow_to_fit(context_, slot.kp, kp.bytes());
  vk::grow_to_fit(context_, slot.indicators, values.bytes());
  vk::fill_buffer(context_, slot.joints, joints.bytes(), [&](std::byte* dst) {
    for (const InputRange& r : d.inputs) {
      std::memcpy(dst, view.joints + r.first * kNumJoints * 3, r.count * kJointBytesPerFrame);
      dst += r.count * kJointBytesPerFrame;
    }
  });
  context_.upload(slot.frame_info, d.frame_info.data(), frame_info.bytes());
  times_.upload_seconds += std::chrono::duration<double>(Clock::now() - t0).count();

  const vk::Pipeline& pipeline = context_.pipeline(kernel_.pipeline_desc({{0, kLocalSize}, {1, indicators}}));
  const Params params{static_cast<uint32_t>(d.out_frames), static_cast<float>(settings_.threshold)};
  vk::CommandSequence& seq = slot.sequence;
  seq.begin();
  seq.bind_pipeline(pipeline);
  seq.bind_buffers({joints.binding(), frame_info.binding(), available.binding(), kp.binding(), values.binding()});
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
  context_.download(slot.kp, out.kp + d.out_first * kNumPhrases, d.out_frames * kNumPhrases);
  if (indicators)
    context_.download(slot.indicators, out.indicators + d.out_first * kNumPhrases,
                      d.out_frames * kNumPhrases * sizeof(float));
  times_.download_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace kpe
