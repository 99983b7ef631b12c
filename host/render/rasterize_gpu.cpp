// Offscreen Vulkan graphics pipeline for the mesh renderer: colour
// (R8G8B8A8_UNORM) and depth attachments in device memory, one render pass,
// one draw per mesh with vertex pulling from storage buffers
// (shaders/render_mesh.vert), then a copy of the colour image into a buffer
// that the host reads. No window, surface or swapchain: it runs on lavapipe.
#include <algorithm>
#include <array>
#include <string>
#include <utility>

#include "host/common/errors.h"
#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/render/rasterize.h"
#include "meshwave/spirv/render_mesh_frag.h"
#include "meshwave/spirv/render_mesh_vert.h"

namespace meshwave::render {

namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;

bool has_stencil(VkFormat format) {
  return format == VK_FORMAT_D32_SFLOAT_S8_UINT || format == VK_FORMAT_D24_UNORM_S8_UINT ||
         format == VK_FORMAT_D16_UNORM_S8_UINT;
}

VkFormat pick_depth_format(gpu::Context& context) {
  for (VkFormat format : {VK_FORMAT_D32_SFLOAT, VK_FORMAT_D32_SFLOAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT,
                          VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D16_UNORM}) {
    VkFormatProperties properties;
    vkGetPhysicalDeviceFormatProperties(context.physical_device(), format, &properties);
    if (properties.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) return format;
  }
  throw VulkanError(context.device_name() + " supports no depth attachment format");
}

void check_color_format(gpu::Context& context) {
  VkFormatProperties properties;
  vkGetPhysicalDeviceFormatProperties(context.physical_device(), kColorFormat, &properties);
  const VkFormatFeatureFlags needed =
      VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  if ((properties.optimalTilingFeatures & needed) != needed)
    throw VulkanError(context.device_name() +
                      " cannot render to and copy from R8G8B8A8_UNORM images (optimal tiling)");
}

// Every Vulkan object of one rasterize_gpu call, destroyed in reverse order.
struct Objects {
  explicit Objects(gpu::Context& c) : context(c) {}
  ~Objects() {
    VkDevice d = context.device();
    if (pipeline) vkDestroyPipeline(d, pipeline, nullptr);
    if (pipeline_layout) vkDestroyPipelineLayout(d, pipeline_layout, nullptr);
    if (descriptor_pool) vkDestroyDescriptorPool(d, descriptor_pool, nullptr);
    if (set_layout) vkDestroyDescriptorSetLayout(d, set_layout, nullptr);
    if (vertex_module) vkDestroyShaderModule(d, vertex_module, nullptr);
    if (fragment_module) vkDestroyShaderModule(d, fragment_module, nullptr);
    if (framebuffer) vkDestroyFramebuffer(d, framebuffer, nullptr);
    if (render_pass) vkDestroyRenderPass(d, render_pass, nullptr);
    for (VkImageView view : views)
      if (view) vkDestroyImageView(d, view, nullptr);
    for (VkImage image : images)
      if (image) vkDestroyImage(d, image, nullptr);
    for (VkDeviceMemory memory : memories)
      if (memory) vkFreeMemory(d, memory, nullptr);
  }
  Objects(const Objects&) = delete;
  Objects& operator=(const Objects&) = delete;

  gpu::Context& context;
  std::array<VkImage, 2> images{};  // colour, depth
  std::array<VkDeviceMemory, 2> memories{};
  std::array<VkImageView, 2> views{};
  VkRenderPass render_pass = VK_NULL_HANDLE;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  VkShaderModule vertex_module = VK_NULL_HANDLE;
  VkShaderModule fragment_module = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
};

void create_attachment(Objects& o, int slot, VkFormat format, VkImageUsageFlags usage,
                       VkImageAspectFlags aspect, uint32_t width, uint32_t height) {
  VkDevice device = o.context.device();
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VK_CHECK(vkCreateImage(device, &info, nullptr, &o.images[slot]));
  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device, o.images[slot], &requirements);
  const uint32_t type =
      o.context.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (type == UINT32_MAX) throw VulkanError("no device-local memory type for a render target image");
  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = type;
  const VkResult result = vkAllocateMemory(device, &allocate, nullptr, &o.memories[slot]);
  if (result != VK_SUCCESS)
    throw VulkanError("cannot allocate " + std::to_string(requirements.size) + " bytes for a " +
                      std::to_string(width) + "x" + std::to_string(height) +
                      " render target: " + gpu::to_string(result));
  VK_CHECK(vkBindImageMemory(device, o.images[slot], o.memories[slot], 0));
  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = o.images[slot];
  view.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view.format = format;
  view.subresourceRange = {aspect, 0, 1, 0, 1};
  VK_CHECK(vkCreateImageView(device, &view, nullptr, &o.views[slot]));
}

void create_render_pass(Objects& o, VkFormat depth_format) {
  std::array<VkAttachmentDescription, 2> attachments{};
  attachments[0].format = kColorFormat;
  attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  attachments[1].format = depth_format;
  attachments[1].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &color_ref;
  subpass.pDepthStencilAttachment = &depth_ref;
  std::array<VkSubpassDependency, 2> dependencies{};
  // Before: the layout transitions and clears wait for nothing earlier but
  // must be ordered with the attachment writes.
  dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[0].dstSubpass = 0;
  dependencies[0].srcStageMask =
      VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  dependencies[0].dstStageMask =
      VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  dependencies[0].srcAccessMask = 0;
  dependencies[0].dstAccessMask =
      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  // After: the colour writes (and the transition to TRANSFER_SRC) happen
  // before the copy into the read-back buffer.
  dependencies[1].srcSubpass = 0;
  dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = static_cast<uint32_t>(attachments.size());
  info.pAttachments = attachments.data();
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = static_cast<uint32_t>(dependencies.size());
  info.pDependencies = dependencies.data();
  VK_CHECK(vkCreateRenderPass(o.context.device(), &info, nullptr, &o.render_pass));
}

template <std::size_t N>
VkShaderModule create_module(gpu::Context& context, const uint32_t (&spirv)[N]) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = N * sizeof(uint32_t);
  info.pCode = spirv;
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(context.device(), &info, nullptr, &module));
  return module;
}

constexpr uint32_t kBindings = 4;  // positions, normals, colours, triangles
constexpr VkShaderStageFlags kPushStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

void create_pipeline(Objects& o) {
  VkDevice device = o.context.device();
  o.vertex_module = create_module(o.context, render_mesh_vert);
  o.fragment_module = create_module(o.context, render_mesh_frag);

  std::array<VkDescriptorSetLayoutBinding, kBindings> bindings{};
  for (uint32_t i = 0; i < kBindings; ++i)
    bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = kBindings;
  set_info.pBindings = bindings.data();
  VK_CHECK(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &o.set_layout));

  VkPushConstantRange range{kPushStages, 0, sizeof(RenderPush)};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &o.set_layout;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(device, &layout_info, nullptr, &o.pipeline_layout));

  std::array<VkPipelineShaderStageCreateInfo, 2> stages{};
  stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = o.vertex_module;
  stages[0].pName = "main";
  stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = o.fragment_module;
  stages[1].pName = "main";
  VkPipelineVertexInputStateCreateInfo vertex_input{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo assembly{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = VK_CULL_MODE_NONE;  // open surfaces: both sides are shown
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = VK_TRUE;
  depth.depthWriteEnable = VK_TRUE;
  depth.depthCompareOp = VK_COMPARE_OP_LESS;
  VkPipelineColorBlendAttachmentState blend_attachment{};
  blend_attachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                    VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = 1;
  blend.pAttachments = &blend_attachment;
  const std::array<VkDynamicState, 2> dynamic_states{VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = static_cast<uint32_t>(dynamic_states.size());
  dynamic.pDynamicStates = dynamic_states.data();

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = static_cast<uint32_t>(stages.size());
  info.pStages = stages.data();
  info.pVertexInputState = &vertex_input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = o.pipeline_layout;
  info.renderPass = o.render_pass;
  info.subpass = 0;
  VK_CHECK(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &o.pipeline));
}

// The four storage buffers of one mesh.
struct MeshBuffers {
  gpu::Buffer positions, normals, colors, triangles;
};

template <class T>
gpu::Buffer upload(gpu::Context& context, std::span<const T> values) {
  gpu::Buffer buffer(context, values.size_bytes());
  buffer.upload(values.data(), values.size_bytes());
  return buffer;
}

}  // namespace

glm::ivec2 gpu_max_target_size() {
  const VkPhysicalDeviceLimits& limits = gpu::Context::shared().properties().limits;
  const uint32_t w =
      std::min({limits.maxImageDimension2D, limits.maxFramebufferWidth, limits.maxViewportDimensions[0]});
  const uint32_t h =
      std::min({limits.maxImageDimension2D, limits.maxFramebufferHeight, limits.maxViewportDimensions[1]});
  return {static_cast<int>(std::min<uint32_t>(w, 1u << 30)),
          static_cast<int>(std::min<uint32_t>(h, 1u << 30))};
}

void rasterize_gpu(std::span<uint8_t> rgba, std::span<const RasterMesh> meshes, const RasterParams& params) {
  check_raster_inputs(rgba, meshes, params);
  gpu::Context& context = gpu::Context::shared();
  if (!context.graphics_available())
    throw VulkanError(context.device_name() + " has no graphics queue: render with --backend cpu");
  const glm::ivec2 max_size = gpu_max_target_size();
  if (params.width > max_size.x || params.height > max_size.y)
    throw InputError("render target " + std::to_string(params.width) + "x" + std::to_string(params.height) +
                     " exceeds the device's limit of " + std::to_string(max_size.x) + "x" +
                     std::to_string(max_size.y) + " pixels (" + context.device_name() + ")");
  check_color_format(context);
  const VkFormat depth_format = pick_depth_format(context);
  const uint32_t width = static_cast<uint32_t>(params.width), height = static_cast<uint32_t>(params.height);

  Objects o(context);
  create_attachment(o, 0, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                    VK_IMAGE_ASPECT_COLOR_BIT, width, height);
  const VkImageAspectFlags depth_aspect =
      VK_IMAGE_ASPECT_DEPTH_BIT | (has_stencil(depth_format) ? VK_IMAGE_ASPECT_STENCIL_BIT : 0);
  create_attachment(o, 1, depth_format, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, depth_aspect, width,
                    height);
  create_render_pass(o, depth_format);
  VkFramebufferCreateInfo framebuffer_info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  framebuffer_info.renderPass = o.render_pass;
  framebuffer_info.attachmentCount = 2;
  framebuffer_info.pAttachments = o.views.data();
  framebuffer_info.width = width;
  framebuffer_info.height = height;
  framebuffer_info.layers = 1;
  VK_CHECK(vkCreateFramebuffer(context.device(), &framebuffer_info, nullptr, &o.framebuffer));
  create_pipeline(o);

  // Buffers and descriptor sets of the meshes that have triangles.
  std::vector<MeshBuffers> buffers;
  std::vector<const RasterMesh*> drawn;
  for (const RasterMesh& mesh : meshes) {
    if (mesh.triangles.empty()) continue;
    buffers.push_back({upload(context, mesh.positions), upload(context, mesh.normals),
                       upload(context, mesh.colors), upload(context, mesh.triangles)});
    drawn.push_back(&mesh);
  }
  std::vector<VkDescriptorSet> sets(drawn.size(), VK_NULL_HANDLE);
  if (!drawn.empty()) {
    VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                   static_cast<uint32_t>(kBindings * drawn.size())};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = static_cast<uint32_t>(drawn.size());
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &pool_size;
    VK_CHECK(vkCreateDescriptorPool(context.device(), &pool_info, nullptr, &o.descriptor_pool));
    std::vector<VkDescriptorSetLayout> layouts(drawn.size(), o.set_layout);
    VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    allocate.descriptorPool = o.descriptor_pool;
    allocate.descriptorSetCount = static_cast<uint32_t>(layouts.size());
    allocate.pSetLayouts = layouts.data();
    VK_CHECK(vkAllocateDescriptorSets(context.device(), &allocate, sets.data()));
    for (std::size_t m = 0; m < drawn.size(); ++m) {
      const gpu::Buffer* per_binding[kBindings] = {&buffers[m].positions, &buffers[m].normals,
                                                   &buffers[m].colors, &buffers[m].triangles};
      std::array<VkDescriptorBufferInfo, kBindings> infos{};
      std::array<VkWriteDescriptorSet, kBindings> writes{};
      for (uint32_t b = 0; b < kBindings; ++b) {
        infos[b] = {per_binding[b]->handle(), 0, VK_WHOLE_SIZE};
        writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[b].dstSet = sets[m];
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[b].pBufferInfo = &infos[b];
      }
      vkUpdateDescriptorSets(context.device(), kBindings, writes.data(), 0, nullptr);
    }
  }

  gpu::Buffer readback(context, rgba.size());
  gpu::CommandRecorder recorder(context, 0);
  VkCommandBuffer cb = recorder.command_buffer();
  std::array<VkClearValue, 2> clears{};
  clears[0].color = {{params.clear_color.r, params.clear_color.g, params.clear_color.b, 0.0f}};
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = o.render_pass;
  begin.framebuffer = o.framebuffer;
  begin.renderArea = {{0, 0}, {width, height}};
  begin.clearValueCount = static_cast<uint32_t>(clears.size());
  begin.pClearValues = clears.data();
  vkCmdBeginRenderPass(cb, &begin, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, o.pipeline);
  vkCmdPushConstants(cb, o.pipeline_layout, kPushStages, 0, sizeof(RenderPush), &params.push);
  for (std::size_t m = 0; m < drawn.size(); ++m) {
    const Viewport& v = drawn[m]->viewport;
    const VkViewport viewport{float(v.x), float(v.y), float(v.width), float(v.height), 0.0f, 1.0f};
    const VkRect2D scissor{{v.x, v.y}, {uint32_t(v.width), uint32_t(v.height)}};
    vkCmdSetViewport(cb, 0, 1, &viewport);
    vkCmdSetScissor(cb, 0, 1, &scissor);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, o.pipeline_layout, 0, 1, &sets[m], 0,
                            nullptr);
    vkCmdDraw(cb, static_cast<uint32_t>(drawn[m]->triangles.size()), 1, 0, 0);
  }
  vkCmdEndRenderPass(cb);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {width, height, 1};
  vkCmdCopyImageToBuffer(cb, o.images[0], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1,
                         &region);
  VkBufferMemoryBarrier to_host{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
  to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
  to_host.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_host.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_host.buffer = readback.handle();
  to_host.offset = 0;
  to_host.size = VK_WHOLE_SIZE;
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 1,
                       &to_host, 0, nullptr);
  recorder.submit();
  readback.download(rgba.data(), rgba.size());
}

}  // namespace meshwave::render
