// Move-only RAII owners of Vulkan objects used by the compute stages:
// buffers, compute pipelines built from embedded SPIR-V, and a command
// recorder that binds storage buffers, dispatches, inserts explicit barriers
// and writes timestamps. A stage records all its passes (e.g. every
// relaxation iteration, every DWT level) into one recorder and submits once.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <span>
#include <vector>

#include "host/gpu/context.h"

namespace meshwave::gpu {

// A storage buffer. Device-local and host-mapped on unified-memory devices
// (lavapipe); device-local with a staging copy for upload/download elsewhere.
class Buffer {
 public:
  Buffer() = default;
  // `bytes` is rounded up to a multiple of 16 (and at least 16).
  Buffer(Context& context, std::size_t bytes);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  std::size_t size() const { return size_; }
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

  // Copies host bytes in at `offset` (waits for the copy on discrete GPUs).
  void upload(const void* data, std::size_t bytes, std::size_t offset = 0);
  // Copies bytes out at `offset`.
  void download(void* data, std::size_t bytes, std::size_t offset = 0) const;

  template <class T>
  void upload(std::span<const T> values, std::size_t offset_elements = 0) {
    upload(values.data(), values.size_bytes(), offset_elements * sizeof(T));
  }
  template <class T>
  void upload(const std::vector<T>& values) {
    upload(values.data(), values.size() * sizeof(T));
  }
  template <class T>
  void download(std::span<T> values, std::size_t offset_elements = 0) const {
    download(values.data(), values.size_bytes(), offset_elements * sizeof(T));
  }
  template <class T>
  std::vector<T> download_vector(std::size_t count) const {
    std::vector<T> out(count);
    download(out.data(), count * sizeof(T));
    return out;
  }

 private:
  void release() noexcept;
  void staged_copy(const void* in, void* out, std::size_t bytes, std::size_t offset) const;

  Context* context_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  void* mapped_ = nullptr;  // non-null on host-visible memory
  std::size_t size_ = 0;
};

// Values of specialization constants, by constant_id = position in the list.
struct Specialization {
  std::vector<uint32_t> values;  // raw 32-bit words (bit_cast floats in)
  static uint32_t f(float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, 4);
    return bits;
  }
};

// What a descriptor binding of a compute pipeline holds.
enum class BindingKind : uint8_t {
  storage_buffer,        // GLSL `buffer` (std430): read and write, any struct
  uniform_texel_buffer,  // GLSL `uniform samplerBuffer` read with texelFetch: read-only,
                         // a typed view (e.g. R32G32B32A32_SFLOAT). On llvmpipe a
                         // texelFetch with a per-invocation address is a vector gather,
                         // while a storage-buffer load is a per-lane loop: cheaper per
                         // element (docs/BENCHMARKS.md "GPU core" measures by how much).
};

// A compute pipeline over descriptor bindings 0..n-1 of set 0 (all storage
// buffers, or the kinds given) with `push_constant_bytes` of push constants.
class ComputePipeline {
 public:
  ComputePipeline() = default;
  ComputePipeline(Context& context, std::span<const uint32_t> spirv, std::vector<BindingKind> kinds,
                  uint32_t push_constant_bytes, const Specialization& specialization = {});
  ComputePipeline(Context& context, std::span<const uint32_t> spirv, uint32_t binding_count,
                  uint32_t push_constant_bytes, const Specialization& specialization = {})
      : ComputePipeline(context, spirv, std::vector<BindingKind>(binding_count, BindingKind::storage_buffer),
                        push_constant_bytes, specialization) {}
  template <std::size_t N>
  ComputePipeline(Context& context, const uint32_t (&spirv)[N], uint32_t binding_count,
                  uint32_t push_constant_bytes, const Specialization& specialization = {})
      : ComputePipeline(context, std::span<const uint32_t>(spirv, N), binding_count,
                        push_constant_bytes, specialization) {}
  template <std::size_t N>
  ComputePipeline(Context& context, const uint32_t (&spirv)[N], std::vector<BindingKind> kinds,
                  uint32_t push_constant_bytes, const Specialization& specialization = {})
      : ComputePipeline(context, std::span<const uint32_t>(spirv, N), std::move(kinds),
                        push_constant_bytes, specialization) {}
  ~ComputePipeline();
  ComputePipeline(ComputePipeline&& other) noexcept;
  ComputePipeline& operator=(ComputePipeline&& other) noexcept;
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  VkPipeline handle() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }
  uint32_t binding_count() const { return static_cast<uint32_t>(kinds_.size()); }
  const std::vector<BindingKind>& binding_kinds() const { return kinds_; }
  uint32_t push_constant_bytes() const { return push_constant_bytes_; }

 private:
  void release() noexcept;
  Context* context_ = nullptr;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  std::vector<BindingKind> kinds_;
  uint32_t push_constant_bytes_ = 0;
};

// The pipeline of `spirv` (no specialization) for `context`, made on first
// use and kept for the life of the process (one per context and shader;
// thread-safe). For kernels whose pipeline never changes.
const ComputePipeline& cached_pipeline(Context& context, std::span<const uint32_t> spirv,
                                       const std::vector<BindingKind>& kinds, uint32_t push_constant_bytes);
template <std::size_t N>
const ComputePipeline& cached_pipeline(Context& context, const uint32_t (&spirv)[N],
                                       const std::vector<BindingKind>& kinds, uint32_t push_constant_bytes) {
  return cached_pipeline(context, std::span<const uint32_t>(spirv, N), kinds, push_constant_bytes);
}

// A buffer bound to one binding, optionally a sub-range. For a
// BindingKind::uniform_texel_buffer binding, `texel_format` names the view's
// format (Binding::texels); storage-buffer sub-range offsets must be multiples
// of 256 bytes, texel-view offsets multiples of 16.
struct Binding {
  const Buffer* buffer;
  std::size_t offset = 0;
  std::size_t range = VK_WHOLE_SIZE;
  VkFormat texel_format = VK_FORMAT_UNDEFINED;
  Binding(const Buffer& b) : buffer(&b) {}  // NOLINT: implicit on purpose
  Binding(const Buffer& b, std::size_t offset_bytes, std::size_t range_bytes)
      : buffer(&b), offset(offset_bytes), range(range_bytes) {}
  // A typed read-only view of `b` (e.g. VK_FORMAT_R32G32B32A32_SFLOAT: texel i
  // is the vec4 at byte offset_bytes + 16 i).
  static Binding texels(const Buffer& b, VkFormat format, std::size_t offset_bytes = 0,
                        std::size_t range_bytes = VK_WHOLE_SIZE) {
    Binding binding(b, offset_bytes, range_bytes);
    binding.texel_format = format;
    return binding;
  }
};

// Records compute work into one primary command buffer; submit() runs it and
// waits. Descriptor sets come from a pool owned by the recorder and grow as
// needed, so one recorder can hold thousands of dispatches.
class CommandRecorder {
 public:
  explicit CommandRecorder(Context& context, uint32_t max_timestamps = 64);
  ~CommandRecorder();
  CommandRecorder(CommandRecorder&&) noexcept;
  CommandRecorder& operator=(CommandRecorder&&) = delete;
  CommandRecorder(const CommandRecorder&) = delete;
  CommandRecorder& operator=(const CommandRecorder&) = delete;

  // Binds `pipeline` and `bindings` (in binding order), pushes constants and
  // dispatches `groups_x*groups_y*groups_z` workgroups.
  void dispatch(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
                const void* push_constants, std::size_t push_bytes, uint32_t groups_x,
                uint32_t groups_y = 1, uint32_t groups_z = 1);
  template <class Push>
  void dispatch(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
                const Push& push, uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1) {
    dispatch(pipeline, bindings, &push, sizeof(Push), groups_x, groups_y, groups_z);
  }
  // As dispatch(), with the workgroup counts read on the device when it runs:
  // a VkDispatchIndirectCommand (3 uint32) at byte `offset` of `indirect`
  // (every Buffer has indirect usage; a count of 0 dispatches nothing). A
  // kernel that wrote the counts must be followed by barrier() first.
  void dispatch_indirect(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
                         const void* push_constants, std::size_t push_bytes, const Buffer& indirect,
                         std::size_t offset);
  template <class Push>
  void dispatch_indirect(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
                         const Push& push, const Buffer& indirect, std::size_t offset) {
    dispatch_indirect(pipeline, bindings, &push, sizeof(Push), indirect, offset);
  }
  // Compute-to-compute (and transfer, and indirect-argument) memory barrier:
  // later dispatches see earlier writes.
  void barrier();
  // Buffer-to-buffer copy (a barrier is the caller's job).
  void copy(const Buffer& source, const Buffer& destination, std::size_t bytes,
            std::size_t source_offset = 0, std::size_t destination_offset = 0);
  // Fills `bytes` of `buffer` with a 32-bit pattern.
  void fill(const Buffer& buffer, uint32_t value, std::size_t bytes = VK_WHOLE_SIZE,
            std::size_t offset = 0);
  // Writes a timestamp after all previous work; returns its slot, or -1 when
  // the device has no timestamps or the slots are used up.
  int timestamp();
  // Ends, submits and waits. The recorder can be reused after reset().
  void submit();
  // Clears the command buffer and descriptor sets for new recording.
  void reset();
  // Milliseconds between two timestamp slots after submit(); 0 if unavailable.
  double elapsed_ms(int begin, int end) const;

  VkCommandBuffer command_buffer() const { return command_buffer_; }
  Context& context() const { return *context_; }

 private:
  VkDescriptorSet allocate_set(VkDescriptorSetLayout layout);
  // Checks the arguments; with `record`, binds the pipeline and its descriptors and pushes the constants.
  void bind(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings,
            const void* push_constants, std::size_t push_bytes, bool record);
  VkBufferView make_texel_view(const Binding& binding, uint32_t index);
  void begin();

  Context* context_;
  VkCommandBuffer command_buffer_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorPool> pools_;
  std::vector<VkBufferView> views_;  // texel views of the recorded dispatches
  VkQueryPool query_pool_ = VK_NULL_HANDLE;
  uint32_t max_timestamps_ = 0;
  uint32_t used_timestamps_ = 0;
  std::vector<uint64_t> timestamps_;
  bool recording_ = false;
};

// Workgroups needed to cover `count` items with `local_size` per group.
inline uint32_t group_count(std::size_t count, uint32_t local_size) {
  return static_cast<uint32_t>((count + local_size - 1) / local_size);
}

}  // namespace meshwave::gpu
