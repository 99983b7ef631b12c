#include "host/gpu/context.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>

namespace meshwave::gpu {

const char* to_string(VkResult result) {
  switch (result) {
#define MESHWAVE_VK_CASE(x) \
  case x:                   \
    return #x;
    MESHWAVE_VK_CASE(VK_SUCCESS)
    MESHWAVE_VK_CASE(VK_NOT_READY)
    MESHWAVE_VK_CASE(VK_TIMEOUT)
    MESHWAVE_VK_CASE(VK_INCOMPLETE)
    MESHWAVE_VK_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    MESHWAVE_VK_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    MESHWAVE_VK_CASE(VK_ERROR_INITIALIZATION_FAILED)
    MESHWAVE_VK_CASE(VK_ERROR_DEVICE_LOST)
    MESHWAVE_VK_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    MESHWAVE_VK_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    MESHWAVE_VK_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    MESHWAVE_VK_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    MESHWAVE_VK_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    MESHWAVE_VK_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    MESHWAVE_VK_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    MESHWAVE_VK_CASE(VK_ERROR_FRAGMENTED_POOL)
    MESHWAVE_VK_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
#undef MESHWAVE_VK_CASE
    default:
      return "VK_ERROR_(unknown)";
  }
}

void throw_vulkan_error(const char* call, VkResult result, const char* file, int line) {
  throw VulkanError(std::string(call) + " failed: " + to_string(result) + " (" + file + ":" +
                    std::to_string(line) + ")");
}

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    std::string message = data && data->pMessage ? data->pMessage : "(no message)";
    std::fprintf(stderr, "meshwave: vulkan validation: %s\n", message.c_str());
    static_cast<Context*>(user)->record_validation_message(std::move(message));
  }
  return VK_FALSE;
}

bool env_flag(const char* name) {
  const char* value = std::getenv(name);
  return value && *value && std::strcmp(value, "0") != 0;
}

// Test hook of the validation plumbing (tests/cli_info_test.cpp): with
// MESHWAVE_VALIDATION_PROBE=create (or destroy) a warning goes through the
// debug messenger right after it is made (or just before it is destroyed),
// as a layer message at context creation (or teardown) would.
void probe(VkInstance instance, const char* when) {
  const char* want = std::getenv("MESHWAVE_VALIDATION_PROBE");
  if (!want || std::strcmp(want, when) != 0) return;
  auto submit = reinterpret_cast<PFN_vkSubmitDebugUtilsMessageEXT>(
      vkGetInstanceProcAddr(instance, "vkSubmitDebugUtilsMessageEXT"));
  if (!submit) return;
  VkDebugUtilsMessengerCallbackDataEXT data{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CALLBACK_DATA_EXT};
  const std::string message = std::string("validation probe (MESHWAVE_VALIDATION_PROBE=") + when + ")";
  data.pMessage = message.c_str();
  submit(instance, VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT,
         VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT, &data);
}

int device_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 1;
    default:
      return 0;
  }
}

bool layer_available(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

constexpr const char* kNoDevice = "no Vulkan device: install mesa-vulkan-drivers, or pass --backend cpu";

}  // namespace

Context::Context(const ContextOptions& options) {
  try {
    init(options);
  } catch (...) {
    destroy();
    throw;
  }
}

void Context::init(const ContextOptions& options) {
  validation_ = options.validation;
  bool sync_validation = options.sync_validation;
  std::string selector = options.device;
  if (options.from_environment) {
    validation_ = validation_ || env_flag("MESHWAVE_VALIDATION");
    const char* v = std::getenv("MESHWAVE_VALIDATION");
    sync_validation = sync_validation || (v && std::strcmp(v, "sync") == 0);
    if (const char* d = std::getenv("MESHWAVE_DEVICE")) selector = d;
  }
  const char* validation_layer = "VK_LAYER_KHRONOS_validation";
  if (validation_ && !layer_available(validation_layer))
    throw VulkanError(
        "MESHWAVE_VALIDATION=1 but VK_LAYER_KHRONOS_validation is missing: install "
        "vulkan-validationlayers");

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "meshwave";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  instance_info.pApplicationInfo = &app;
  std::vector<const char*> extensions;
  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  const VkValidationFeatureEnableEXT enabled_features[] = {
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enabled_features;
  if (validation_) {
    instance_info.enabledLayerCount = 1;
    instance_info.ppEnabledLayerNames = &validation_layer;
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    messenger_info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info.pfnUserCallback = debug_callback;
    messenger_info.pUserData = this;
    instance_info.pNext = &messenger_info;  // also catch instance creation messages
    if (sync_validation) {
      // The layer provides the extension whose structure carries the feature
      // switch; chained before the messenger's create info, whose own pNext
      // must stay null (it is passed to vkCreateDebugUtilsMessengerEXT too).
      extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
      features.pNext = &messenger_info;
      instance_info.pNext = &features;
    }
  }
  instance_info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  instance_info.ppEnabledExtensionNames = extensions.data();
  VkResult result = vkCreateInstance(&instance_info, nullptr, &instance_);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER || result == VK_ERROR_INITIALIZATION_FAILED)
    throw VulkanError(kNoDevice);
  VK_CHECK(result);

  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw VulkanError("vkCreateDebugUtilsMessengerEXT is missing");
    VK_CHECK(create(instance_, &messenger_info, nullptr, &messenger_));
    probe(instance_, "create");
  }

  uint32_t count = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
  if (count == 0) throw VulkanError(kNoDevice);
  std::vector<VkPhysicalDevice> devices(count);
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));

  auto compute_family = [](VkPhysicalDevice device) -> int {
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &n, families.data());
    // Prefer a family that can also draw (offscreen rendering, host/render);
    // every desktop GPU and lavapipe has one. Else any compute family.
    const VkQueueFlags both = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (uint32_t i = 0; i < n; ++i)
      if ((families[i].queueFlags & both) == both) return static_cast<int>(i);
    for (uint32_t i = 0; i < n; ++i)
      if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return static_cast<int>(i);
    return -1;
  };

  int chosen = -1;
  if (!selector.empty()) {
    char* end = nullptr;
    const long index = std::strtol(selector.c_str(), &end, 10);
    if (end && *end == '\0') {
      if (index < 0 || index >= static_cast<long>(count))
        throw VulkanError("MESHWAVE_DEVICE=" + selector + ": no such device (there are " +
                          std::to_string(count) + ")");
      chosen = static_cast<int>(index);
    } else {
      for (uint32_t i = 0; i < count && chosen < 0; ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devices[i], &p);
        if (std::string(p.deviceName).find(selector) != std::string::npos) chosen = static_cast<int>(i);
      }
      if (chosen < 0) throw VulkanError("MESHWAVE_DEVICE=" + selector + ": no device name contains it");
    }
    if (compute_family(devices[chosen]) < 0)
      throw VulkanError("MESHWAVE_DEVICE=" + selector + ": device has no compute queue");
  } else {
    int best_rank = -1;
    for (uint32_t i = 0; i < count; ++i) {
      VkPhysicalDeviceProperties p;
      vkGetPhysicalDeviceProperties(devices[i], &p);
      const int rank = device_rank(p.deviceType);
      if (compute_family(devices[i]) >= 0 && rank > best_rank) {
        best_rank = rank;
        chosen = static_cast<int>(i);
      }
    }
    if (chosen < 0) throw VulkanError(kNoDevice);
  }
  physical_device_ = devices[chosen];
  queue_family_ = static_cast<uint32_t>(compute_family(physical_device_));
  vkGetPhysicalDeviceProperties(physical_device_, &properties_);
  vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_properties_);
  const VkMemoryPropertyFlags unified = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT |
                                        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                        VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  // Host-visible device-local memory counts as unified only on devices that
  // really share memory; a discrete GPU's small BAR window does not.
  unified_memory_ = properties_.deviceType != VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU &&
                    find_memory_type(~0u, unified) != UINT32_MAX;

  uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, families.data());
  graphics_ = (families[queue_family_].queueFlags & VK_QUEUE_GRAPHICS_BIT) != 0;
  if (families[queue_family_].timestampValidBits > 0)
    timestamp_period_ns_ = properties_.limits.timestampPeriod;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = queue_family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  // Optional shader features, enabled where the device has them (see the accessors).
  VkPhysicalDeviceFeatures supported{}, enabled{};
  vkGetPhysicalDeviceFeatures(physical_device_, &supported);
  enabled.shaderInt64 = supported.shaderInt64;
  shader_int64_ = supported.shaderInt64 == VK_TRUE;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.pEnabledFeatures = &enabled;
  VK_CHECK(vkCreateDevice(physical_device_, &device_info, nullptr, &device_));
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = queue_family_;
  VK_CHECK(vkCreateCommandPool(device_, &pool_info, nullptr, &command_pool_));
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence_));
}

Context::~Context() {
  destroy();
}

namespace {
std::atomic<uint64_t> g_validation_messages{0};
// Allocated and never freed: contexts destroyed during static destruction still find it.
std::mutex& hooks_mutex() {
  static std::mutex* mutex = new std::mutex;
  return *mutex;
}
std::vector<std::function<void(Context&)>>& destroy_hooks() {
  static auto* hooks = new std::vector<std::function<void(Context&)>>;
  return *hooks;
}
}  // namespace

void Context::on_destroy(std::function<void(Context&)> hook) {
  std::lock_guard<std::mutex> lock(hooks_mutex());
  destroy_hooks().push_back(std::move(hook));
}

uint64_t Context::validation_message_count() {
  return g_validation_messages.load();
}

void Context::destroy() noexcept {
  if (device_) {
    vkDeviceWaitIdle(device_);
    std::vector<std::function<void(Context&)>> hooks;
    {
      std::lock_guard<std::mutex> lock(hooks_mutex());
      hooks = destroy_hooks();
    }
    for (const auto& hook : hooks) hook(*this);
    if (fence_) vkDestroyFence(device_, fence_, nullptr);
    if (command_pool_) vkDestroyCommandPool(device_, command_pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
  }
  if (messenger_) {
    probe(instance_, "destroy");
    auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy_messenger) destroy_messenger(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance_) {
    vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
  }
}

namespace {
std::atomic<int> g_teardown_exit_code{0};

// Destroys a context; with exit_on_teardown_messages set, a validation
// message during its destruction ends the process with that code.
void destroy_checked(std::unique_ptr<Context>& context) {
  if (!context) return;
  const uint64_t before = Context::validation_message_count();
  context.reset();
  const int code = g_teardown_exit_code.load();
  if (code != 0 && Context::validation_message_count() != before) {
    std::fprintf(stderr, "meshwave: %llu Vulkan validation message(s) while destroying the shared context\n",
                 static_cast<unsigned long long>(Context::validation_message_count() - before));
    std::fflush(stderr);
    std::_Exit(code);
  }
}

// The process-wide context. Constant-initialized, so destroyed after every
// static object made later (the tests' cached sessions hold GPU objects).
struct SharedContext {
  std::unique_ptr<Context> context;
  ~SharedContext() { destroy_checked(context); }
};
SharedContext g_shared;
std::mutex g_shared_mutex;
}  // namespace

Context& Context::shared() {
  std::lock_guard<std::mutex> lock(g_shared_mutex);
  if (!g_shared.context) g_shared.context = std::make_unique<Context>();
  return *g_shared.context;
}

std::future<void> Context::warm_up_shared() {
  return std::async(std::launch::async, [] {
    try {
      shared();
    } catch (const std::exception&) {
      // shared() throws again, with the same message, where the context is needed.
    }
  });
}

Context* Context::shared_if_created() {
  std::lock_guard<std::mutex> lock(g_shared_mutex);
  return g_shared.context.get();
}

void Context::release_shared() {
  std::unique_ptr<Context> released;
  {
    std::lock_guard<std::mutex> lock(g_shared_mutex);
    released = std::move(g_shared.context);
  }
  destroy_checked(released);
}

void Context::exit_on_teardown_messages(int code) {
  g_teardown_exit_code.store(code);
}

std::vector<std::string> Context::take_validation_messages() {
  std::lock_guard<std::mutex> lock(messages_mutex_);
  std::vector<std::string> out;
  out.swap(messages_);
  return out;
}

void Context::record_validation_message(std::string message) {
  g_validation_messages.fetch_add(1);
  std::lock_guard<std::mutex> lock(messages_mutex_);
  messages_.push_back(std::move(message));
}

void Context::submit_and_wait(VkCommandBuffer command_buffer) {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &command_buffer;
  VK_CHECK(vkResetFences(device_, 1, &fence_));
  VK_CHECK(vkQueueSubmit(queue_, 1, &submit, fence_));
  VK_CHECK(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX));
}

uint32_t Context::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const {
  for (uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (memory_properties_.memoryTypes[i].propertyFlags & required) == required)
      return i;
  return UINT32_MAX;
}

bool vulkan_available() {
  try {
    (void)Context::shared();
    return true;
  } catch (const VulkanError&) {
    return false;
  }
}

}  // namespace meshwave::gpu
