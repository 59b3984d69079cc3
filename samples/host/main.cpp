// A host engine that takes the GI from the installed lpv package (samples/host/README.md).
//
// Everything in `Host` is what a host already has: its own instance, device, queue, command
// buffer, meshes in its own vertex layout, its own G-buffer pass and images. What it adds for
// the GI is marked "GI glue": the requirements before the device, the lent device, the module,
// and per frame the G-buffer imports, the geometry callback, add() and record().
//
// Renders a closed room (red and green walls, a block, the sun through an opening in the
// ceiling), writes the indirect layer as a PFM image (linear floats) and exits 0 when that light
// is non-zero and finite, the validation layer reported nothing and the engine made no
// submission of its own.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/graph/executor.hpp"
#include "engine/scene/camera.hpp"
#include "engine/vk/context.hpp"
#include "engine/vk/pipeline.hpp"
#include "engine/vk/shaders.hpp"
#include "gbuffer_frag.h"
#include "gbuffer_vert.h"
#include "lpv/lpv_module.hpp"

namespace {

constexpr uint32_t kWidth = 320, kHeight = 240;

void check(VkResult r, const char* what) {
    if (r != VK_SUCCESS)
        throw std::runtime_error(std::string(what) + " failed: " + std::to_string(r));
}

// ---------------------------------------------------------------------------------------------
// The host's own world: meshes with normal before position, 16-bit indices, one colour each.
struct Vertex {
    float normal[3];
    float position[3];
};

struct Mesh {
    std::vector<Vertex> vertices;
    std::vector<uint16_t> indices;
    glm::vec3 color;
};

// A quad with corner p and edges a, b; its normal a x b.
void quad(Mesh& m, glm::vec3 p, glm::vec3 a, glm::vec3 b) {
    const glm::vec3 n = glm::normalize(glm::cross(a, b));
    const auto base = uint16_t(m.vertices.size());
    for (glm::vec3 c : {p, p + a, p + a + b, p + b}) {
        m.vertices.push_back({{n.x, n.y, n.z}, {c.x, c.y, c.z}});
    }
    for (uint16_t i : {0, 1, 2, 0, 2, 3}) m.indices.push_back(uint16_t(base + i));
}

// A 4 m room facing inwards, with a 1.2 m opening in the ceiling, and a block on the floor.
std::vector<Mesh> room() {
    const glm::vec3 x(4, 0, 0), y(0, 3, 0), z(0, 0, 4);
    Mesh white{{}, {}, glm::vec3(0.75f)}, red{{}, {}, glm::vec3(0.7f, 0.1f, 0.1f)},
        green{{}, {}, glm::vec3(0.1f, 0.6f, 0.15f)}, block{{}, {}, glm::vec3(0.7f, 0.7f, 0.5f)};
    quad(white, glm::vec3(0), z, x);        // floor, up
    quad(white, glm::vec3(0, 0, 0), x, y);  // back wall (z = 0), facing +z
    quad(red, glm::vec3(0), y, z);          // left wall (x = 0), facing +x
    quad(green, x, z, y);                   // right wall (x = 4), facing -x
    quad(white, glm::vec3(0, 0, 4), y, x);  // front wall (z = 4), facing -z
    // Ceiling (y = 3, facing down) around an opening over x 1.4..2.6, z 1.4..2.6.
    const float o0 = 1.4f, o1 = 2.6f;
    quad(white, glm::vec3(0, 3, 0), x, glm::vec3(0, 0, o0));
    quad(white, glm::vec3(0, 3, o1), x, glm::vec3(0, 0, 4 - o1));
    quad(white, glm::vec3(0, 3, o0), glm::vec3(o0, 0, 0), glm::vec3(0, 0, o1 - o0));
    quad(white, glm::vec3(o1, 3, o0), glm::vec3(4 - o1, 0, 0), glm::vec3(0, 0, o1 - o0));
    // The block: 1 m, its faces outwards.
    const glm::vec3 b0(2.4f, 0, 0.8f), bx(1, 0, 0), by(0, 1, 0), bz(0, 0, 1);
    quad(block, b0 + by, bz, bx);  // top
    quad(block, b0, bx, by);       // -z
    quad(block, b0 + bz, by, bx);  // +z
    quad(block, b0, by, bz);       // -x
    quad(block, b0 + bx, bz, by);  // +x
    return {white, red, green, block};
}

// ---------------------------------------------------------------------------------------------
// The host's Vulkan: instance, device, queue, memory, a G-buffer pass. Nothing of the engine.
struct Host {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t family = 0;
    std::mutex queue_mutex;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    std::vector<VkDeviceMemory> memories;
    std::vector<VkBuffer> buffers;
    struct Image {
        VkImage image = VK_NULL_HANDLE;
        VkImageView view = VK_NULL_HANDLE;
        VkFormat format = VK_FORMAT_UNDEFINED;
        VkImageUsageFlags usage = 0;
    };
    std::vector<Image> images;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;

    uint32_t memory_type(uint32_t bits, VkMemoryPropertyFlags props) const {
        VkPhysicalDeviceMemoryProperties mp;
        vkGetPhysicalDeviceMemoryProperties(physical, &mp);
        for (uint32_t i = 0; i < mp.memoryTypeCount; ++i) {
            if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & props) == props) return i;
        }
        throw std::runtime_error("no memory type");
    }
    VkDeviceMemory allocate(VkMemoryRequirements req, VkMemoryPropertyFlags props) {
        VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = memory_type(req.memoryTypeBits, props);
        VkDeviceMemory m = VK_NULL_HANDLE;
        check(vkAllocateMemory(device, &ai, nullptr, &m), "vkAllocateMemory");
        memories.push_back(m);
        return m;
    }
    // Host-visible (simple, and enough here); returns the mapped pointer through `mapped`.
    VkBuffer buffer(VkDeviceSize size, VkBufferUsageFlags usage, const void* data, void** mapped) {
        VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bi.size = size;
        bi.usage = usage;
        VkBuffer b = VK_NULL_HANDLE;
        check(vkCreateBuffer(device, &bi, nullptr, &b), "vkCreateBuffer");
        buffers.push_back(b);
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(device, b, &req);
        VkDeviceMemory m = allocate(
            req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        check(vkBindBufferMemory(device, b, m, 0), "vkBindBufferMemory");
        void* p = nullptr;
        check(vkMapMemory(device, m, 0, size, 0, &p), "vkMapMemory");
        if (data) std::memcpy(p, data, size);
        if (mapped) *mapped = p;
        return b;
    }
    Image image(VkFormat format, VkImageUsageFlags usage) {
        VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
        ii.imageType = VK_IMAGE_TYPE_2D;
        ii.format = format;
        ii.extent = {kWidth, kHeight, 1};
        ii.mipLevels = ii.arrayLayers = 1;
        ii.samples = VK_SAMPLE_COUNT_1_BIT;
        ii.usage = usage;
        Image img{VK_NULL_HANDLE, VK_NULL_HANDLE, format, usage};
        check(vkCreateImage(device, &ii, nullptr, &img.image), "vkCreateImage");
        VkMemoryRequirements req;
        vkGetImageMemoryRequirements(device, img.image, &req);
        check(vkBindImageMemory(device, img.image,
                                allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT), 0),
              "vkBindImageMemory");
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = img.image;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = format;
        const bool depth = format == VK_FORMAT_D32_SFLOAT;
        vi.subresourceRange = {
            VkImageAspectFlags(depth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT), 0, 1,
            0, 1};
        check(vkCreateImageView(device, &vi, nullptr, &img.view), "vkCreateImageView");
        images.push_back(img);
        return img;
    }
    VkShaderModule shader(const uint32_t* code, size_t bytes) const {
        VkShaderModuleCreateInfo si{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        si.codeSize = bytes;
        si.pCode = code;
        VkShaderModule m = VK_NULL_HANDLE;
        check(vkCreateShaderModule(device, &si, nullptr, &m), "vkCreateShaderModule");
        return m;
    }
    // The host's G-buffer pipeline: its own shaders and vertex layout, dynamic rendering.
    void create_gbuffer_pipeline() {
        VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 80};
        VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        li.pushConstantRangeCount = 1;
        li.pPushConstantRanges = &range;
        check(vkCreatePipelineLayout(device, &li, nullptr, &layout), "vkCreatePipelineLayout");
        VkShaderModule vs = shader(gbuffer_vert, sizeof(gbuffer_vert));
        VkShaderModule fs = shader(gbuffer_frag, sizeof(gbuffer_frag));
        VkPipelineShaderStageCreateInfo stages[2] = {
            {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
             VK_SHADER_STAGE_VERTEX_BIT, vs, "main", nullptr},
            {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
             VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main", nullptr}};
        VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
        VkVertexInputAttributeDescription attrs[2] = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)}};
        VkPipelineVertexInputStateCreateInfo vi{
            VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = 2;
        vi.pVertexAttributeDescriptions = attrs;
        VkPipelineInputAssemblyStateCreateInfo ia{
            VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        VkViewport viewport{0, 0, float(kWidth), float(kHeight), 0, 1};
        VkRect2D scissor{{0, 0}, {kWidth, kHeight}};
        VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
        vp.viewportCount = vp.scissorCount = 1;
        vp.pViewports = &viewport;
        vp.pScissors = &scissor;
        VkPipelineRasterizationStateCreateInfo rs{
            VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
        rs.cullMode = VK_CULL_MODE_NONE;
        rs.lineWidth = 1.0f;
        VkPipelineMultisampleStateCreateInfo ms{
            VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
        ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        VkPipelineDepthStencilStateCreateInfo ds{
            VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
        ds.depthTestEnable = ds.depthWriteEnable = VK_TRUE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS;
        VkPipelineColorBlendAttachmentState blend[2]{};
        blend[0].colorWriteMask = blend[1].colorWriteMask = 0xF;
        VkPipelineColorBlendStateCreateInfo cb{
            VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
        cb.attachmentCount = 2;
        cb.pAttachments = blend;
        const VkFormat colors[2] = {eng::frame::kAlbedoFormat, eng::frame::kNormalFormat};
        VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
        ri.colorAttachmentCount = 2;
        ri.pColorAttachmentFormats = colors;
        ri.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
        VkGraphicsPipelineCreateInfo pi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
        pi.pNext = &ri;
        pi.stageCount = 2;
        pi.pStages = stages;
        pi.pVertexInputState = &vi;
        pi.pInputAssemblyState = &ia;
        pi.pViewportState = &vp;
        pi.pRasterizationState = &rs;
        pi.pMultisampleState = &ms;
        pi.pDepthStencilState = &ds;
        pi.pColorBlendState = &cb;
        pi.layout = layout;
        check(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &pi, nullptr, &pipeline),
              "vkCreateGraphicsPipelines");
        vkDestroyShaderModule(device, vs, nullptr);
        vkDestroyShaderModule(device, fs, nullptr);
    }
    ~Host() {
        if (device) {
            vkDeviceWaitIdle(device);  // the host's own device: its own choice
            vkDestroyPipeline(device, pipeline, nullptr);
            vkDestroyPipelineLayout(device, layout, nullptr);
            for (const Image& i : images) {
                vkDestroyImageView(device, i.view, nullptr);
                vkDestroyImage(device, i.image, nullptr);
            }
            for (VkBuffer b : buffers) vkDestroyBuffer(device, b, nullptr);
            for (VkDeviceMemory m : memories) vkFreeMemory(device, m, nullptr);
            vkDestroyFence(device, fence, nullptr);
            vkDestroyCommandPool(device, pool, nullptr);
            vkDestroyDevice(device, nullptr);
        }
        if (instance) vkDestroyInstance(instance, nullptr);
    }
};

void barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
             VkImageLayout to, VkPipelineStageFlags2 src, VkAccessFlags2 src_access,
             VkPipelineStageFlags2 dst, VkAccessFlags2 dst_access) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = src;
    b.srcAccessMask = src_access;
    b.dstStageMask = dst;
    b.dstAccessMask = dst_access;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, 1, 0, 1};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
}

bool has_layer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const auto& l : layers) {
        if (std::strcmp(l.layerName, name) == 0) return true;
    }
    return false;
}

void write_pfm(const std::string& path, const std::vector<float>& rgba) {
    std::ofstream f(path, std::ios::binary);
    f << "PF\n" << kWidth << " " << kHeight << "\n-1.0\n";
    for (uint32_t y = kHeight; y-- > 0;) {  // PFM rows go bottom to top
        for (uint32_t x = 0; x < kWidth; ++x)
            f.write(reinterpret_cast<const char*>(&rgba[(size_t(y) * kWidth + x) * 4]), 12);
    }
    if (!f) throw std::runtime_error("cannot write " + path);
}

int run(const std::string& out_path) {
    Host host;
    // GI glue: what the GI needs, before the device exists (the compute paths: no geometry
    // shader), with what the engine core needs.
    eng::vk::DeviceRequirements needs =
        lpv::device_requirements(lpv::Injection::Compute, lpv::Propagator::ComputeGather);
    needs.merge(eng::vk::engine_requirements());

    // The host's instance, with validation so that this program can say it is clean.
    const char* layer = "VK_LAYER_KHRONOS_validation";
    if (!has_layer(layer)) {
        std::fprintf(stderr,
                     "error: %s is not installed (Debian: vulkan-validationlayers); this "
                     "check needs it\n",
                     layer);
        return 1;
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "lpv host sample";
    app.apiVersion = VK_API_VERSION_1_3;
    const char* debug_utils = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkInstanceCreateInfo ii{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ii.pApplicationInfo = &app;
    ii.enabledLayerCount = 1;
    ii.ppEnabledLayerNames = &layer;
    ii.enabledExtensionCount = 1;
    ii.ppEnabledExtensionNames = &debug_utils;
    check(vkCreateInstance(&ii, nullptr, &host.instance), "vkCreateInstance");
    uint32_t count = 1;
    vkEnumeratePhysicalDevices(host.instance, &count, &host.physical);
    if (count == 0) throw std::runtime_error("no Vulkan device");

    // The host's device, enabling what `needs` lists (GI glue: the optional features where the
    // device has them, and the extensions the features need).
    eng::vk::DeviceEnables enables(host.physical, needs);
    if (!enables.missing().empty()) {
        std::string missing;
        for (const auto& m : enables.missing()) missing += " " + m;
        throw std::runtime_error("the device lacks what the GI needs:" + missing);
    }
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = host.family;  // lavapipe and most GPUs: family 0 does everything
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.pNext = enables.chain();
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.enabledExtensionCount = uint32_t(enables.extension_names().size());
    di.ppEnabledExtensionNames = enables.extension_names().data();
    check(vkCreateDevice(host.physical, &di, nullptr, &host.device), "vkCreateDevice");
    vkGetDeviceQueue(host.device, host.family, 0, &host.queue);
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.queueFamilyIndex = host.family;
    check(vkCreateCommandPool(host.device, &pi, nullptr, &host.pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = host.pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(host.device, &ai, &host.cmd), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check(vkCreateFence(host.device, &fi, nullptr, &host.fence), "vkCreateFence");

    // The host's meshes, G-buffer and targets.
    struct HostMesh {
        VkBuffer vertices, indices;
        uint32_t index_count;
        glm::vec3 color;
    };
    std::vector<HostMesh> meshes;
    for (const Mesh& m : room()) {
        meshes.push_back(
            {host.buffer(m.vertices.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                         m.vertices.data(), nullptr),
             host.buffer(m.indices.size() * 2, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, m.indices.data(),
                         nullptr),
             uint32_t(m.indices.size()), m.color});
    }
    const auto sampled = VK_IMAGE_USAGE_SAMPLED_BIT;
    const Host::Image albedo =
        host.image(eng::frame::kAlbedoFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | sampled);
    const Host::Image normal =
        host.image(eng::frame::kNormalFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | sampled);
    const Host::Image depth =
        host.image(eng::frame::kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | sampled);
    const Host::Image indirect = host.image(
        eng::frame::kHdrFormat, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    void* readback_memory = nullptr;
    const VkBuffer readback =
        host.buffer(VkDeviceSize(kWidth) * kHeight * 8, VK_BUFFER_USAGE_TRANSFER_DST_BIT, nullptr,
                    &readback_memory);
    host.create_gbuffer_pipeline();

    eng::scene::Camera camera;
    camera.position = glm::vec3(2.0f, 1.5f, 3.9f);
    camera.forward = glm::normalize(glm::vec3(0.0f, -0.1f, -1.0f));
    camera.up =
        glm::normalize(glm::cross(glm::cross(camera.forward, glm::vec3(0, 1, 0)), camera.forward));
    camera.vertical_fov = 1.2f;
    const eng::scene::CameraMatrices view =
        eng::scene::camera_matrices(camera, float(kWidth) / float(kHeight));
    eng::scene::DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.25f, -1.0f, -0.15f));
    sun.irradiance = 1000.0f;  // W/m^2: the volumes do not care about units

    int status = 1;
    {
        // GI glue: lend the device, make the module and what records its graph.
        eng::vk::ExternalDevice lent;
        lent.instance = host.instance;
        lent.physical_device = host.physical;
        lent.device = host.device;
        lent.queue = host.queue;
        lent.queue_family = host.family;
        lent.enabled_features = enables.features();
        lent.enabled_extensions = enables.extensions();
        lent.debug_utils = true;
        lent.queue_mutex = &host.queue_mutex;
        eng::vk::Context context(lent, needs);
        eng::vk::ShaderLibrary shaders(context);
        eng::vk::PipelineCache pipelines(context, shaders);
        eng::rg::GraphExecutor executor(context, pipelines);
        lpv::LpvModule gi(context);

        // One frame, all in the host's command buffer.
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        check(vkBeginCommandBuffer(host.cmd, &bi), "vkBeginCommandBuffer");
        // The host's G-buffer pass.
        for (const Host::Image* i : {&albedo, &normal}) {
            barrier(host.cmd, i->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                    VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        }
        barrier(host.cmd, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                VK_ACCESS_2_NONE,
                VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                    VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        VkRenderingAttachmentInfo colors[2]{};
        for (int i = 0; i < 2; ++i) {
            colors[i].sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
            colors[i].imageView = i == 0 ? albedo.view : normal.view;
            colors[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            colors[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
            colors[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        }
        VkRenderingAttachmentInfo depth_att{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        depth_att.imageView = depth.view;
        depth_att.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth_att.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        depth_att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        depth_att.clearValue.depthStencil = {1.0f, 0};
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, {kWidth, kHeight}};
        ri.layerCount = 1;
        ri.colorAttachmentCount = 2;
        ri.pColorAttachments = colors;
        ri.pDepthAttachment = &depth_att;
        vkCmdBeginRendering(host.cmd, &ri);
        vkCmdBindPipeline(host.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, host.pipeline);
        for (const HostMesh& m : meshes) {
            const VkDeviceSize zero = 0;
            vkCmdBindVertexBuffers(host.cmd, 0, 1, &m.vertices, &zero);
            vkCmdBindIndexBuffer(host.cmd, m.indices, 0, VK_INDEX_TYPE_UINT16);
            struct {
                glm::mat4 view_proj;
                glm::vec4 color;
            } push{view.view_proj, glm::vec4(m.color, 1.0f)};
            vkCmdPushConstants(host.cmd, host.layout,
                               VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                               sizeof(push), &push);
            vkCmdDrawIndexed(host.cmd, m.index_count, 1, 0, 0, 0);
        }
        vkCmdEndRendering(host.cmd);

        // GI glue, per frame: the G-buffer and the target imported, the host's meshes as the
        // geometry, the GI added and recorded after the G-buffer pass.
        eng::rg::RenderGraph graph;
        const auto import = [&](const Host::Image& i, const std::string& name,
                                eng::rg::ResourceState state) {
            eng::rg::ImportedImage im;
            im.image = i.image;
            im.view = i.view;
            im.info = eng::rg::ImageInfo::image_2d(i.format, kWidth, kHeight);
            im.usage = i.usage;
            im.initial = state;
            graph.blackboard().put(name, graph.import_image(name, im));
        };
        const eng::rg::ResourceState written_color{VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                                   VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                                   VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
        import(albedo, eng::frame::kAlbedo, written_color);
        import(normal, eng::frame::kNormal, written_color);
        import(
            depth, eng::frame::kDepth,
            {VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
             VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT});
        import(indirect, eng::frame::kIndirect, {});
        lpv::FrameInputs in;
        in.geometry = eng::frame::Geometry{};
        in.geometry->bounds = {glm::vec3(0.0f), glm::vec3(4.0f, 3.0f, 4.0f)};
        in.geometry->draw = [&](eng::frame::GeometryPass& pass) {
            for (const HostMesh& m : meshes) {
                eng::frame::MeshDraw d;
                d.mesh.vertex_buffer = m.vertices;
                d.mesh.stride = sizeof(Vertex);
                d.mesh.position_offset = offsetof(Vertex, position);
                d.mesh.normal_offset = offsetof(Vertex, normal);
                d.mesh.index_buffer = m.indices;
                d.mesh.index_type = VK_INDEX_TYPE_UINT16;
                d.mesh.index_count = m.index_count;
                d.base_color = glm::vec4(m.color, 1.0f);
                pass.draw(d);
            }
        };
        in.camera = view;
        in.sun = sun;
        in.resolution = {kWidth, kHeight};
        const eng::rg::ImageHandle result = gi.add(graph, in);
        graph.mark_output(result);
        const uint64_t frame = executor.record(graph.compile(), host.cmd);

        // The host's own readback of its target (left in GENERAL by the resolve's storage write).
        barrier(host.cmd, indirect.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL,
                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {kWidth, kHeight, 1};
        vkCmdCopyImageToBuffer(host.cmd, indirect.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               readback, 1, &region);
        check(vkEndCommandBuffer(host.cmd), "vkEndCommandBuffer");
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &host.cmd;
        {
            std::lock_guard lock(host.queue_mutex);
            check(vkQueueSubmit(host.queue, 1, &submit, host.fence), "vkQueueSubmit");
        }
        check(vkWaitForFences(host.device, 1, &host.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        executor.completed(frame);  // GI glue: the host's fence has signalled

        // Half floats to floats (the host reads its own image).
        std::vector<float> rgba(size_t(kWidth) * kHeight * 4);
        const auto* half = static_cast<const uint16_t*>(readback_memory);
        double sum = 0;
        bool finite = true;
        for (size_t i = 0; i < rgba.size(); ++i) {
            const uint16_t h = half[i];
            const int exponent = (h >> 10) & 31, mantissa = h & 1023;
            float v = exponent == 0    ? std::ldexp(float(mantissa), -24)
                      : exponent == 31 ? INFINITY
                                       : std::ldexp(float(mantissa | 1024), exponent - 25);
            if (h & 0x8000) v = -v;
            rgba[i] = v;
            finite = finite && std::isfinite(v);
            if (i % 4 != 3) sum += v;
        }
        write_pfm(out_path, rgba);
        const double mean = sum / double(size_t(kWidth) * kHeight * 3);
        const uint32_t errors = context.validation().errors();
        std::printf(
            "device: %s\nindirect light: mean %.4g W/(m^2 sr), %s; written to %s\n"
            "validation errors: %u (sees messages: %s); engine submissions: %llu\n",
            context.info().name.c_str(), mean, finite ? "finite" : "NOT FINITE", out_path.c_str(),
            errors, context.validation().sees_messages() ? "yes" : "no",
            static_cast<unsigned long long>(context.immediate_submissions()));
        status = mean > 0.0 && finite && errors == 0 && context.validation().sees_messages() &&
                         context.immediate_submissions() == 0
                     ? 0
                     : 1;
    }
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc > 1 ? argv[1] : "lpv_host_indirect.pfm");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
