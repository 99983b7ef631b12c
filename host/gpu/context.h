// Vulkan compute context: instance, one physical device, one compute queue.
//
// Device choice: discrete > integrated > virtual > CPU (lavapipe), unless
// MESHWAVE_DEVICE=<index or name substring> says otherwise. With
// MESHWAVE_VALIDATION=1 (tests always set it) VK_LAYER_KHRONOS_validation is
// enabled with a debug messenger that records every message; tests fail on any.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <vector>

#include "host/common/errors.h"

namespace meshwave::gpu {

// Throws VulkanError "<call> failed: VK_ERROR_... (file:line)".
#define VK_CHECK(call)                                                                  \
  do {                                                                                  \
    const VkResult vk_check_result_ = (call);                                           \
    if (vk_check_result_ != VK_SUCCESS)                                                 \
      ::meshwave::gpu::throw_vulkan_error(#call, vk_check_result_, __FILE__, __LINE__); \
  } while (0)

[[noreturn]] void throw_vulkan_error(const char* call, VkResult result, const char* file, int line);
const char* to_string(VkResult result);

struct ContextOptions {
  // Enable VK_LAYER_KHRONOS_validation; default: MESHWAVE_VALIDATION=1 (or =sync) in the environment.
  bool validation = false;
  // With validation, also the layer's synchronization validation
  // (VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT: read/write
  // hazards between commands without a barrier); default:
  // MESHWAVE_VALIDATION=sync in the environment.
  bool sync_validation = false;
  // Device index or name substring; default: MESHWAVE_DEVICE. Empty = best device.
  std::string device;
  // Read validation and device from the environment (overrides the two above).
  bool from_environment = true;
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // The process-wide context, created on first use with ContextOptions{}.
  // Throws VulkanError ("no Vulkan device: install mesa-vulkan-drivers, or pass
  // --backend cpu") when there is none.
  static Context& shared();
  // Starts creating the process-wide context on another thread, so that the driver's start
  // (instance, device, queue: tens of ms on lavapipe) overlaps the caller's work, such as
  // reading an asset; the first shared() waits for it. A failure there is dropped: shared()
  // then tries again and throws. The returned future waits for the thread when destroyed.
  static std::future<void> warm_up_shared();
  // The process-wide context if shared() has created it, else nullptr.
  static Context* shared_if_created();
  // Destroys the process-wide context now (a later shared() makes a new
  // one), so that its teardown is checked too: the CLI and the tests call it
  // before they look at validation_message_count().
  static void release_shared();
  // With a non-zero code, a validation message while the process-wide
  // context is destroyed (release_shared(), or at exit, after main has
  // chosen the exit status) ends the process with that code. The tests set
  // it (tests/support/test_main.cpp): their cached sessions hold GPU objects
  // until static destruction, so the context goes last.
  static void exit_on_teardown_messages(int code);

  // Validation messages (warnings and errors) of every context of the
  // process so far, including those of instance and device creation and
  // destruction (never reset).
  static uint64_t validation_message_count();

  // Registers a function called with every context just before its device is
  // destroyed: the caches of pipelines keyed by a context drop its entries
  // there (a context destroyed with objects still alive is a validation
  // error, and a later context at the same address must not find them).
  // Hooks are never removed: register once per cache, from a cache that
  // outlives every context (allocated, never destroyed).
  static void on_destroy(std::function<void(Context&)> hook);

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_device_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  VkCommandPool command_pool() const { return command_pool_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_properties_; }
  std::string device_name() const { return properties_.deviceName; }
  // True when some memory type is both device-local and host-visible and
  // coherent (lavapipe, integrated GPUs): buffers are then mapped directly.
  bool unified_memory() const { return unified_memory_; }
  // Nanoseconds per timestamp tick; 0 when the queue has no timestamps.
  double timestamp_period_ns() const { return timestamp_period_ns_; }
  bool validation_enabled() const { return validation_; }
  // True when the queue also supports graphics (offscreen rendering). The
  // queue family is chosen with GRAPHICS|COMPUTE when the device has one.
  bool graphics_available() const { return graphics_; }
  // Shaders may use 64-bit integers (the shaderInt64 feature, enabled when supported).
  bool shader_int64() const { return shader_int64_; }

  // Validation messages (warnings and errors) recorded since the last take.
  std::vector<std::string> take_validation_messages();
  // Called by the debug messenger.
  void record_validation_message(std::string message);

  // Submits one command buffer and waits for it (fence).
  void submit_and_wait(VkCommandBuffer command_buffer);

  // Finds a memory type index with `required` flags among `type_bits`;
  // returns UINT32_MAX when none.
  uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const;

 private:
  void init(const ContextOptions& options);
  void destroy() noexcept;

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_properties_{};
  bool unified_memory_ = false;
  bool validation_ = false;
  bool graphics_ = false;
  bool shader_int64_ = false;
  double timestamp_period_ns_ = 0.0;
  std::mutex messages_mutex_;
  std::vector<std::string> messages_;
  std::mutex queue_mutex_;
};

// True when a Vulkan device can be created (used to pick a default backend).
bool vulkan_available();

}  // namespace meshwave::gpu
