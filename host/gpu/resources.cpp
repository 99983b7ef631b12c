#include "host/gpu/resources.h"

#include <algorithm>
#include <mutex>
#include <memory>
#include <map>
#include <cassert>
#include <utility>

namespace meshwave::gpu {

// ---- Buffer -----------------------------------------------------------------

namespace {

struct RawBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;
};

RawBuffer create_raw(Context& context, std::size_t bytes, VkBufferUsageFlags usage,
                     bool host_visible) {
  RawBuffer raw;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = bytes;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VK_CHECK(vkCreateBuffer(context.device(), &info, nullptr, &raw.buffer));
  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(context.device(), raw.buffer, &requirements);
  const VkMemoryPropertyFlags host =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  uint32_t type = UINT32_MAX;
  if (host_visible) {
    type = context.find_memory_type(requirements.memoryTypeBits,
                                    host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    if (type == UINT32_MAX) type = context.find_memory_type(requirements.memoryTypeBits, host);
  } else {
    type = context.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  }
  if (type == UINT32_MAX) {
    vkDestroyBuffer(context.device(), raw.buffer, nullptr);
    throw VulkanError("no suitable Vulkan memory type for a buffer of " + std::to_string(bytes) +
                      " bytes");
  }
  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = type;
  const VkResult result = vkAllocateMemory(context.device(), &allocate, nullptr, &raw.memory);
  if (result != VK_SUCCESS) {
    vkDestroyBuffer(context.device(), raw.buffer, nullptr);
    throw VulkanError("cannot allocate " + std::to_string(bytes) + " bytes of Vulkan memory: " +
                      to_string(result));
  }
  VK_CHECK(vkBindBufferMemory(context.device(), raw.buffer, raw.memory, 0));
  if (host_visible) VK_CHECK(vkMapMemory(context.device(), raw.memory, 0, VK_WHOLE_SIZE, 0, &raw.mapped));
  return raw;
}

void destroy_raw(Context& context, RawBuffer& raw) {
  if (raw.mapped) vkUnmapMemory(context.device(), raw.memory);
  if (raw.buffer) vkDestroyBuffer(context.device(), raw.buffer, nullptr);
  if (raw.memory) vkFreeMemory(context.device(), raw.memory, nullptr);
  raw = {};
}

constexpr VkBufferUsageFlags kStorageUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                             VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
                                             VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                             VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                                             VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;

}  // namespace

Buffer::Buffer(Context& context, std::size_t bytes) : context_(&context) {
  size_ = std::max<std::size_t>(16, (bytes + 15) / 16 * 16);
  RawBuffer raw = create_raw(context, size_, kStorageUsage, context.unified_memory());
  buffer_ = raw.buffer;
  memory_ = raw.memory;
  mapped_ = raw.mapped;
}

Buffer::~Buffer() { release(); }

void Buffer::release() noexcept {
  if (!context_) return;
  RawBuffer raw{buffer_, memory_, mapped_};
  destroy_raw(*context_, raw);
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
  size_ = 0;
}

Buffer::Buffer(Buffer&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      buffer_(std::exchange(other.buffer_, VK_NULL_HANDLE)),
      memory_(std::exchange(other.memory_, VK_NULL_HANDLE)),
      mapped_(std::exchange(other.mapped_, nullptr)),
      size_(std::exchange(other.size_, 0)) {}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    mapped_ = std::exchange(other.mapped_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

void Buffer::upload(const void* data, std::size_t bytes, std::size_t offset) {
  if (bytes == 0) return;
  if (offset + bytes > size_)
    throw VulkanError("buffer upload of " + std::to_string(bytes) + " bytes at " +
                      std::to_string(offset) + " overruns a buffer of " + std::to_string(size_));
  if (mapped_) {
    std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
    return;
  }
  staged_copy(data, nullptr, bytes, offset);
}

void Buffer::download(void* data, std::size_t bytes, std::size_t offset) const {
  if (bytes == 0) return;
  if (offset + bytes > size_)
    throw VulkanError("buffer download of " + std::to_string(bytes) + " bytes at " +
                      std::to_string(offset) + " overruns a buffer of " + std::to_string(size_));
  if (mapped_) {
    std::memcpy(data, static_cast<const char*>(mapped_) + offset, bytes);
    return;
  }
  staged_copy(nullptr, data, bytes, offset);
}

void Buffer::staged_copy(const void* in, void* out, std::size_t bytes, std::size_t offset) const {
  Context& context = *context_;
  RawBuffer staging = create_raw(context, bytes, kStorageUsage, true);
  try {
    if (in) std::memcpy(staging.mapped, in, bytes);
    CommandRecorder recorder(context, 0);
    VkBufferCopy region{};
    region.size = bytes;
    if (in) {
      region.dstOffset = offset;
      vkCmdCopyBuffer(recorder.command_buffer(), staging.buffer, buffer_, 1, &region);
    } else {
      region.srcOffset = offset;
      vkCmdCopyBuffer(recorder.command_buffer(), buffer_, staging.buffer, 1, &region);
    }
    recorder.submit();
    if (out) std::memcpy(out, staging.mapped, bytes);
  } catch (...) {
    destroy_raw(context, staging);
    throw;
  }
  destroy_raw(context, staging);
}

// ---- ComputePipeline --------------------------------------------------------

namespace {
VkDescriptorType descriptor_type(BindingKind kind) {
  switch (kind) {
    case BindingKind::storage_buffer:
      return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    case BindingKind::uniform_texel_buffer:
      return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  }
  return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}
}  // namespace

ComputePipeline::ComputePipeline(Context& context, std::span<const uint32_t> spirv,
                                 std::vector<BindingKind> kinds, uint32_t push_constant_bytes,
                                 const Specialization& specialization)
    : context_(&context), kinds_(std::move(kinds)), push_constant_bytes_(push_constant_bytes) {
  const auto binding_count = static_cast<uint32_t>(kinds_.size());
  try {
    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = spirv.size_bytes();
    module_info.pCode = spirv.data();
    VK_CHECK(vkCreateShaderModule(context.device(), &module_info, nullptr, &module_));

    std::vector<VkDescriptorSetLayoutBinding> bindings(binding_count);
    for (uint32_t i = 0; i < binding_count; ++i) {
      bindings[i].binding = i;
      bindings[i].descriptorType = descriptor_type(kinds_[i]);
      bindings[i].descriptorCount = 1;
      bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = binding_count;
    set_info.pBindings = bindings.data();
    VK_CHECK(vkCreateDescriptorSetLayout(context.device(), &set_info, nullptr, &set_layout_));

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = push_constant_bytes ? &range : nullptr;
    VK_CHECK(vkCreatePipelineLayout(context.device(), &layout_info, nullptr, &layout_));

    std::vector<VkSpecializationMapEntry> entries(specialization.values.size());
    for (uint32_t i = 0; i < entries.size(); ++i) entries[i] = {i, i * 4u, 4u};
    VkSpecializationInfo spec_info{};
    spec_info.mapEntryCount = static_cast<uint32_t>(entries.size());
    spec_info.pMapEntries = entries.data();
    spec_info.dataSize = specialization.values.size() * 4;
    spec_info.pData = specialization.values.data();

    VkComputePipelineCreateInfo pipeline_info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    pipeline_info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    pipeline_info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pipeline_info.stage.module = module_;
    pipeline_info.stage.pName = "main";
    pipeline_info.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec_info;
    pipeline_info.layout = layout_;
    VK_CHECK(vkCreateComputePipelines(context.device(), VK_NULL_HANDLE, 1, &pipeline_info, nullptr,
                                      &pipeline_));
  } catch (...) {
    release();
    throw;
  }
}

ComputePipeline::~ComputePipeline() { release(); }

void ComputePipeline::release() noexcept {
  if (!context_) return;
  VkDevice device = context_->device();
  if (pipeline_) vkDestroyPipeline(device, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(device, set_layout_, nullptr);
  if (module_) vkDestroyShaderModule(device, module_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  module_ = VK_NULL_HANDLE;
}

ComputePipeline::ComputePipeline(ComputePipeline&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      module_(std::exchange(other.module_, VK_NULL_HANDLE)),
      set_layout_(std::exchange(other.set_layout_, VK_NULL_HANDLE)),
      layout_(std::exchange(other.layout_, VK_NULL_HANDLE)),
      pipeline_(std::exchange(other.pipeline_, VK_NULL_HANDLE)),
      kinds_(std::move(other.kinds_)),
      push_constant_bytes_(other.push_constant_bytes_) {}

ComputePipeline& ComputePipeline::operator=(ComputePipeline&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    module_ = std::exchange(other.module_, VK_NULL_HANDLE);
    set_layout_ = std::exchange(other.set_layout_, VK_NULL_HANDLE);
    layout_ = std::exchange(other.layout_, VK_NULL_HANDLE);
    pipeline_ = std::exchange(other.pipeline_, VK_NULL_HANDLE);
    kinds_ = std::move(other.kinds_);
    push_constant_bytes_ = other.push_constant_bytes_;
  }
  return *this;
}

const ComputePipeline& cached_pipeline(Context& context, std::span<const uint32_t> spirv,
                                       const std::vector<BindingKind>& kinds, uint32_t push_constant_bytes) {
  // Allocated once and never freed, so that a context destroyed during static
  // destruction can still empty it (Context::on_destroy).
  static std::mutex& mutex = *new std::mutex;
  static auto& cache = *new std::map<std::pair<Context*, const uint32_t*>, std::unique_ptr<ComputePipeline>>;
  static const bool hooked = (Context::on_destroy([](Context& gone) {
                                std::lock_guard<std::mutex> lock(mutex);
                                std::erase_if(cache, [&](const auto& e) { return e.first.first == &gone; });
                              }),
                              true);
  (void)hooked;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{&context, spirv.data()}];
  if (!slot) slot = std::make_unique<ComputePipeline>(context, spirv, kinds, push_constant_bytes);
  assert(slot->binding_kinds() == kinds && slot->push_constant_bytes() == push_constant_bytes);
  return *slot;
}

// ---- CommandRecorder --------------------------------------------------------

namespace {
constexpr uint32_t kSetsPerPool = 256;
}

CommandRecorder::CommandRecorder(Context& context, uint32_t max_timestamps) : context_(&context) {
  VkCommandBufferAllocateInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  info.commandPool = context.command_pool();
  info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  info.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(context.device(), &info, &command_buffer_));
  if (max_timestamps > 0 && context.timestamp_period_ns() > 0) {
    VkQueryPoolCreateInfo query{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    query.queryType = VK_QUERY_TYPE_TIMESTAMP;
    query.queryCount = max_timestamps;
    VK_CHECK(vkCreateQueryPool(context.device(), &query, nullptr, &query_pool_));
    max_timestamps_ = max_timestamps;
  }
  begin();
}

CommandRecorder::CommandRecorder(CommandRecorder&& other) noexcept
    : context_(other.context_),
      command_buffer_(std::exchange(other.command_buffer_, VK_NULL_HANDLE)),
      pools_(std::move(other.pools_)),
      views_(std::move(other.views_)),
      query_pool_(std::exchange(other.query_pool_, VK_NULL_HANDLE)),
      max_timestamps_(other.max_timestamps_),
      used_timestamps_(other.used_timestamps_),
      timestamps_(std::move(other.timestamps_)),
      recording_(std::exchange(other.recording_, false)) {}

CommandRecorder::~CommandRecorder() {
  VkDevice device = context_->device();
  if (command_buffer_) {
    if (recording_) vkEndCommandBuffer(command_buffer_);
    vkFreeCommandBuffers(device, context_->command_pool(), 1, &command_buffer_);
  }
  for (VkDescriptorPool pool : pools_) vkDestroyDescriptorPool(device, pool, nullptr);
  for (VkBufferView view : views_) vkDestroyBufferView(device, view, nullptr);
  if (query_pool_) vkDestroyQueryPool(device, query_pool_, nullptr);
}

void CommandRecorder::begin() {
  VkCommandBufferBeginInfo begin_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin_info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(command_buffer_, &begin_info));
  recording_ = true;
  if (query_pool_) vkCmdResetQueryPool(command_buffer_, query_pool_, 0, max_timestamps_);
  used_timestamps_ = 0;
}

VkDescriptorSet CommandRecorder::allocate_set(VkDescriptorSetLayout layout) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (!pools_.empty()) {
      VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
      info.descriptorPool = pools_.back();
      info.descriptorSetCount = 1;
      info.pSetLayouts = &layout;
      VkDescriptorSet set = VK_NULL_HANDLE;
      const VkResult result = vkAllocateDescriptorSets(context_->device(), &info, &set);
      if (result == VK_SUCCESS) return set;
      if (result != VK_ERROR_OUT_OF_POOL_MEMORY && result != VK_ERROR_FRAGMENTED_POOL)
        VK_CHECK(result);
    }
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * 8},
                                          {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kSetsPerPool * 4}};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = kSetsPerPool;
    pool_info.poolSizeCount = 2;
    pool_info.pPoolSizes = sizes;
    VkDescriptorPool pool;
    VK_CHECK(vkCreateDescriptorPool(context_->device(), &pool_info, nullptr, &pool));
    pools_.push_back(pool);
  }
  throw VulkanError("cannot allocate a descriptor set");
}

void CommandRecorder::dispatch(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
                               const void* push_constants, std::size_t push_bytes, uint32_t groups_x,
                               uint32_t groups_y, uint32_t groups_z) {
  const bool empty = groups_x == 0 || groups_y == 0 || groups_z == 0;
  bind(pipeline, bindings, push_constants, push_bytes, !empty);  // checks the arguments either way
  if (empty) return;
  vkCmdDispatch(command_buffer_, groups_x, groups_y, groups_z);
}

void CommandRecorder::dispatch_indirect(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
                                        const void* push_constants, std::size_t push_bytes,
                                        const Buffer& indirect, std::size_t offset) {
  if (offset % 4 != 0 || offset + 12 > indirect.size())
    throw VulkanError("dispatch_indirect: offset " + std::to_string(offset) + " in a buffer of " +
                      std::to_string(indirect.size()) + " bytes");
  bind(pipeline, bindings, push_constants, push_bytes, true);
  vkCmdDispatchIndirect(command_buffer_, indirect.handle(), offset);
}

void CommandRecorder::bind(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
                           const void* push_constants, std::size_t push_bytes, bool record) {
  assert(recording_);
  if (bindings.size() != pipeline.binding_count())
    throw VulkanError("dispatch with " + std::to_string(bindings.size()) +
                      " buffers for a pipeline of " + std::to_string(pipeline.binding_count()));
  if (push_bytes != pipeline.push_constant_bytes())
    throw VulkanError("dispatch with " + std::to_string(push_bytes) +
                      " bytes of push constants for a pipeline of " +
                      std::to_string(pipeline.push_constant_bytes()));
  if (!record) return;
  const std::vector<BindingKind>& kinds = pipeline.binding_kinds();
  VkDescriptorSet set = allocate_set(pipeline.set_layout());
  std::vector<VkDescriptorBufferInfo> infos(bindings.size());
  std::vector<VkBufferView> set_views(bindings.size(), VK_NULL_HANDLE);
  std::vector<VkWriteDescriptorSet> writes(bindings.size());
  uint32_t i = 0;
  for (const Binding& b : bindings) {
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = descriptor_type(kinds[i]);
    if (kinds[i] == BindingKind::uniform_texel_buffer) {
      set_views[i] = make_texel_view(b, i);
      writes[i].pTexelBufferView = &set_views[i];
    } else {
      if (b.texel_format != VK_FORMAT_UNDEFINED)
        throw VulkanError("dispatch: binding " + std::to_string(i) +
                          " is a storage buffer but was given a texel view");
      infos[i] = {b.buffer->handle(), b.offset, b.range};
      writes[i].pBufferInfo = &infos[i];
    }
    ++i;
  }
  vkUpdateDescriptorSets(context_->device(), static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
  vkCmdBindPipeline(command_buffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
  vkCmdBindDescriptorSets(command_buffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0, 1,
                          &set, 0, nullptr);
  if (push_bytes)
    vkCmdPushConstants(command_buffer_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                       static_cast<uint32_t>(push_bytes), push_constants);
}

VkBufferView CommandRecorder::make_texel_view(const Binding& binding, uint32_t index) {
  const std::string where = "dispatch: texel binding " + std::to_string(index);
  if (binding.texel_format == VK_FORMAT_UNDEFINED)
    throw VulkanError(where + " needs a format (Binding::texels)");
  std::size_t texel_bytes = 0;
  switch (binding.texel_format) {
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SINT:
      texel_bytes = 4;
      break;
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_R32G32_UINT:
    case VK_FORMAT_R32G32_SINT:
      texel_bytes = 8;
      break;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_UINT:
    case VK_FORMAT_R32G32B32A32_SINT:
      texel_bytes = 16;
      break;
    default:
      throw VulkanError(where + ": unsupported texel format " + std::to_string(binding.texel_format));
  }
  const VkPhysicalDeviceLimits& limits = context_->properties().limits;
  const std::size_t size = binding.buffer->size();
  if (binding.offset % limits.minTexelBufferOffsetAlignment != 0 || binding.offset >= size)
    throw VulkanError(where + ": offset " + std::to_string(binding.offset) + " is not a multiple of " +
                      std::to_string(limits.minTexelBufferOffsetAlignment) + " inside the buffer");
  std::size_t range = binding.range == VK_WHOLE_SIZE ? size - binding.offset : binding.range;
  range -= range % texel_bytes;
  if (binding.offset + range > size || range == 0)
    throw VulkanError(where + ": range " + std::to_string(binding.range) + " overruns a buffer of " +
                      std::to_string(size) + " bytes");
  if (range / texel_bytes > limits.maxTexelBufferElements)
    throw VulkanError(where + ": " + std::to_string(range / texel_bytes) +
                      " texels exceed the device's maxTexelBufferElements (" +
                      std::to_string(limits.maxTexelBufferElements) + ")");
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = binding.buffer->handle();
  info.format = binding.texel_format;
  info.offset = binding.offset;
  info.range = range;
  VkBufferView view = VK_NULL_HANDLE;
  VK_CHECK(vkCreateBufferView(context_->device(), &info, nullptr, &view));
  views_.push_back(view);
  return view;
}

void CommandRecorder::barrier() {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                          VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
                          VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  vkCmdPipelineBarrier(command_buffer_, stages, stages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1, &barrier, 0,
                       nullptr, 0, nullptr);
}

void CommandRecorder::copy(const Buffer& source, const Buffer& destination, std::size_t bytes,
                           std::size_t source_offset, std::size_t destination_offset) {
  VkBufferCopy region{source_offset, destination_offset, bytes};
  vkCmdCopyBuffer(command_buffer_, source.handle(), destination.handle(), 1, &region);
}

void CommandRecorder::fill(const Buffer& buffer, uint32_t value, std::size_t bytes, std::size_t offset) {
  vkCmdFillBuffer(command_buffer_, buffer.handle(), offset, bytes, value);
}

int CommandRecorder::timestamp() {
  if (!query_pool_ || used_timestamps_ >= max_timestamps_) return -1;
  vkCmdWriteTimestamp(command_buffer_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, query_pool_, used_timestamps_);
  return static_cast<int>(used_timestamps_++);
}

void CommandRecorder::submit() {
  assert(recording_);
  VK_CHECK(vkEndCommandBuffer(command_buffer_));
  recording_ = false;
  context_->submit_and_wait(command_buffer_);
  timestamps_.assign(used_timestamps_, 0);
  if (used_timestamps_ > 0)
    VK_CHECK(vkGetQueryPoolResults(context_->device(), query_pool_, 0, used_timestamps_,
                                   timestamps_.size() * sizeof(uint64_t), timestamps_.data(),
                                   sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
}

void CommandRecorder::reset() {
  if (recording_) {
    VK_CHECK(vkEndCommandBuffer(command_buffer_));
    recording_ = false;
  }
  VK_CHECK(vkResetCommandBuffer(command_buffer_, 0));
  for (VkDescriptorPool pool : pools_) VK_CHECK(vkResetDescriptorPool(context_->device(), pool, 0));
  for (VkBufferView view : views_) vkDestroyBufferView(context_->device(), view, nullptr);
  views_.clear();
  begin();
}

double CommandRecorder::elapsed_ms(int begin, int end) const {
  if (begin < 0 || end < 0 || static_cast<std::size_t>(end) >= timestamps_.size() ||
      static_cast<std::size_t>(begin) >= timestamps_.size())
    return 0.0;
  return static_cast<double>(timestamps_[end] - timestamps_[begin]) * context_->timestamp_period_ns() * 1e-6;
}

}  // namespace meshwave::gpu
