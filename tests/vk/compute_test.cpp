// Compute nodes on the device, with results read back to the host.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/resources.hpp"
#include "engine/vk/transfer.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

using rg::ImageHandle;
using rg::NodeBuilder;
using rg::RenderGraph;
using rg::Usage;

struct FillPush {
    float offset;
    uint32_t width, height;
};

// A host-visible buffer the graph copies into and the host reads after the frame.
rg::BufferHandle import_readback(RenderGraph& g, const vk::Buffer& buffer) {
    rg::ImportedBuffer imp;
    imp.buffer = buffer.handle();
    imp.info.size = buffer.size();
    imp.final = rg::ResourceState{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT,
                                  VK_ACCESS_2_HOST_READ_BIT};
    return g.import_buffer("readback", imp);
}

vk::Buffer readback_buffer(vk::Context& ctx, uint32_t w, uint32_t h) {
    return vk::Buffer(ctx, {VkDeviceSize(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                            vk::MemoryUsage::Readback, "readback"});
}

// An R32F image cleared to `clear` by a transfer node "clear <name>".
ImageHandle cleared_image(RenderGraph& g, const std::string& name, uint32_t w, uint32_t h,
                          VkClearColorValue clear = {}) {
    ImageHandle image = g.create_image(name, rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, w, h));
    return g
        .add_node("clear " + name, rg::NodeKind::Transfer,
                  [image, clear](rg::NodeContext& c) {
                      VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
                      vkCmdClearColorImage(c.cmd(), c.image(image), c.layout(image), &clear, 1,
                                           &range);
                  })
        .write(image, Usage::TransferDst);
}

// Runs the graph and expects an eng::Error whose message holds every one of `parts`.
void expect_error(rg::GraphExecutor& executor, RenderGraph& g,
                  std::initializer_list<const char*> parts) {
    try {
        executor.run(g.compile());
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string m = e.what();
        for (const char* part : parts) EXPECT_NE(m.find(part), std::string::npos) << m;
    }
}

std::vector<float> read_values(const vk::Buffer& host, uint32_t w, uint32_t h) {
    std::vector<float> out(size_t(w) * h);
    host.invalidate();
    std::memcpy(out.data(), host.mapped(), out.size() * 4);
    return out;
}

// fill (compute, storage image) -> copy to `host` (transfer).
void add_fill(RenderGraph& g, const vk::Buffer& host, const std::string& shader, uint32_t w,
              uint32_t h, float offset) {
    struct Fill {
        ImageHandle image;
    };
    const Fill& fill = g.add_compute_node<Fill>(
        "fill",
        [&](NodeBuilder& b, Fill& d) {
            d.image = b.write(
                b.create_image("values", rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, w, h)));
        },
        [shader, offset, w, h](const Fill& d, rg::NodeContext& c) {
            const auto& p = c.compute_pipeline(shader);
            c.bind(p, {{0, d.image}});
            c.push(FillPush{offset, w, h});
            c.dispatch_threads(w, h);
        });
    struct Copy {
        ImageHandle src;
        rg::BufferHandle dst;
    };
    const auto dst = import_readback(g, host);
    g.add_transfer_node<Copy>(
        "copy",
        [&](NodeBuilder& b, Copy& d) {
            d.src = b.read(fill.image, Usage::TransferSrc);
            d.dst = b.write(dst, Usage::TransferDst);
        },
        [w, h](const Copy& d, rg::NodeContext& c) {
            VkBufferImageCopy region{};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {w, h, 1};
            vkCmdCopyImageToBuffer(c.cmd(), c.image(d.src), c.layout(d.src), c.buffer(d.dst), 1,
                                   &region);
        });
}

std::vector<float> run_fill(GpuTest& t, vk::Context& ctx, vk::PipelineCache& pipelines,
                            const std::string& shader, uint32_t w, uint32_t h, float offset) {
    (void)t;
    vk::Buffer host = readback_buffer(ctx, w, h);
    RenderGraph g;
    add_fill(g, host, shader, w, h, offset);
    rg::GraphExecutor executor(ctx, pipelines);
    executor.run(g.compile());
    return read_values(host, w, h);
}

// A host's own command pool, command buffer and fence on the context's queue.
struct HostCommands {
    vk::Context& ctx;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;

    explicit HostCommands(vk::Context& context) : ctx(context) {
        VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pi.queueFamilyIndex = ctx.queue_family();
        ENG_VK_CHECK(vkCreateCommandPool(ctx.device(), &pi, nullptr, &pool));
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        ENG_VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd));
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        ENG_VK_CHECK(vkCreateFence(ctx.device(), &fi, nullptr, &fence));
    }
    ~HostCommands() {
        vkDestroyFence(ctx.device(), fence, nullptr);
        vkDestroyCommandPool(ctx.device(), pool, nullptr);
    }
    void begin() {
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        ENG_VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    }
    void submit_and_wait() {
        ENG_VK_CHECK(vkEndCommandBuffer(cmd));
        VkCommandBufferSubmitInfo ci{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
        ci.commandBuffer = cmd;
        VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
        si.commandBufferInfoCount = 1;
        si.pCommandBufferInfos = &ci;
        ENG_VK_CHECK(vkQueueSubmit2(ctx.queue(), 1, &si, fence));
        ENG_VK_CHECK(vkWaitForFences(ctx.device(), 1, &fence, VK_TRUE, UINT64_MAX));
        ENG_VK_CHECK(vkResetFences(ctx.device(), 1, &fence));
    }
};

class Compute : public GpuTest {};

TEST_F(Compute, NodeWritesAnImageThatIsReadBack) {
    const uint32_t w = 37, h = 23;  // not a multiple of the 8x8 workgroup
    const auto values = run_fill(*this, context(), pipelines(), "tests/fill.comp", w, h, 0.5f);
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            ASSERT_FLOAT_EQ(values[y * w + x], float(x + w * y) + 0.5f) << x << "," << y;
        }
    }
}

TEST_F(Compute, ShaderVariantsComeFromPerVariantDefines) {
    const uint32_t w = 16, h = 4;
    const auto values =
        run_fill(*this, context(), pipelines(), "tests/fill.scaled.comp", w, h, 1.0f);
    for (uint32_t i = 0; i < w * h; ++i) ASSERT_FLOAT_EQ(values[i], float(i) * 3.0f + 1.0f);
}

TEST_F(Compute, ShaderPathFilesWinOverEmbeddedShadersAndOthersStayEmbedded) {
    // The scaled variant's SPIR-V saved as tests/fill.comp.spv in a search folder: asked for,
    // the file replaces the embedded tests/fill.comp; a shader it does not hold stays embedded.
    const std::filesystem::path dir = output_dir() / "shader_path";
    std::filesystem::create_directories(dir / "tests");
    std::span<const uint32_t> scaled;
    for (const vk::EmbeddedShader& s : embedded_shaders()) {
        if (s.name == "tests/fill.scaled.comp") scaled = s.words;
    }
    ASSERT_FALSE(scaled.empty());
    {
        std::ofstream out(dir / "tests" / "fill.comp.spv", std::ios::binary);
        out.write(reinterpret_cast<const char*>(scaled.data()),
                  static_cast<std::streamsize>(scaled.size_bytes()));
    }
    vk::ShaderLibrary library(context(), {dir});
    vk::PipelineCache cache(context(), library);
    const uint32_t w = 16, h = 4;
    const auto values = run_fill(*this, context(), cache, "tests/fill.comp", w, h, 1.0f);
    for (uint32_t i = 0; i < w * h; ++i) ASSERT_FLOAT_EQ(values[i], float(i) * 3.0f + 1.0f);
    EXPECT_EQ(library.get("tests/fill.comp").origin, (dir / "tests" / "fill.comp.spv").string());
    EXPECT_EQ(library.get("tests/sum.comp").origin, "embedded");
}

TEST_F(Compute, AGraphRecordedIntoAHostCommandBufferRunsWhenTheHostSubmitsIt) {
    // Three frames through two slots: the third reuses the first's transients and uniforms,
    // which is right only because the host reported the first one completed.
    const uint32_t w = 16, h = 8;
    HostCommands host(context());
    rg::GraphExecutor executor(context(), pipelines());
    for (int frame = 0; frame < 3; ++frame) {
        vk::Buffer out = readback_buffer(context(), w, h);
        RenderGraph g;
        add_fill(g, out, "tests/fill.comp", w, h, float(frame));
        host.begin();
        const uint64_t number = executor.record(g.compile(), host.cmd);
        EXPECT_EQ(number, uint64_t(frame + 1));
        host.submit_and_wait();
        executor.completed(number);
        const auto values = read_values(out, w, h);
        for (uint32_t i = 0; i < w * h; ++i) ASSERT_FLOAT_EQ(values[i], float(i + frame));
        if (executor.timestamps_supported()) {
            EXPECT_EQ(executor.timings().size(), 2u);  // fill and copy, timed by the host's frame
        }
    }
    EXPECT_EQ(executor.frames_submitted(), 3u);
}

TEST_F(Compute, UploadsRecordedIntoTheHostsCommandBufferMakeNoSubmissionOfTheirOwn) {
    // An upload batch and a graph that reads what it uploads, both in one host command buffer.
    const uint32_t w = 8, h = 8, n = w * h;
    std::vector<float> add(n);
    for (uint32_t i = 0; i < n; ++i) add[i] = float(3 * i);
    vk::Buffer add_buffer(
        context(), {n * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    vk::MemoryUsage::GpuOnly, "add"});
    vk::Buffer out(context(),
                   {n * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback, "out"});
    HostCommands host(context());
    rg::GraphExecutor executor(context(), pipelines());
    const uint64_t before = context().immediate_submissions();
    vk::UploadBatch uploads(context());
    uploads.buffer(add_buffer, vk::as_bytes(add));
    EXPECT_EQ(uploads.pending(), 1u);
    EXPECT_EQ(uploads.staging_bytes(), n * 4u);
    EXPECT_THROW(uploads.release(), Error);  // not recorded yet: the data would be lost

    RenderGraph g;
    rg::ImportedBuffer ib;
    ib.buffer = add_buffer.handle();
    ib.info.size = n * 4;
    const auto src = g.import_buffer("add", ib);
    rg::ImportedBuffer ob;
    ob.buffer = out.handle();
    ob.info.size = n * 4;
    ob.final = rg::ResourceState{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT,
                                 VK_ACCESS_2_HOST_READ_BIT};
    auto dst = g.import_buffer("out", ob);
    rg::NodeBuilder copy = g.add_node("copy", rg::NodeKind::Transfer, [&](rg::NodeContext& c) {
        VkBufferCopy region{0, 0, n * 4};
        vkCmdCopyBuffer(c.cmd(), c.buffer(src), c.buffer(dst), 1, &region);
    });
    copy.read(src, rg::Usage::TransferSrc);
    dst = copy.write(dst, rg::Usage::TransferDst);

    host.begin();
    uploads.record(host.cmd);
    const uint64_t number = executor.record(g.compile(), host.cmd);
    host.submit_and_wait();
    executor.completed(number);
    uploads.release();
    EXPECT_EQ(uploads.staging_bytes(), 0u);
    EXPECT_EQ(context().immediate_submissions(), before);
    const float* v = static_cast<const float*>(out.mapped());
    for (uint32_t i = 0; i < n; ++i) ASSERT_FLOAT_EQ(v[i], float(3 * i));
}

TEST_F(Compute, AHostFrameNotReportedCompletedIsAnErrorWhenItsSlotComesRound) {
    const uint32_t w = 8, h = 8;
    HostCommands host(context());
    rg::GraphExecutor executor(context(), pipelines());
    // Two frames in one host command buffer, each writing its own buffer.
    vk::Buffer out_a = readback_buffer(context(), w, h), out_b = readback_buffer(context(), w, h);
    RenderGraph a, b;
    add_fill(a, out_a, "tests/fill.comp", w, h, 0.0f);
    add_fill(b, out_b, "tests/fill.comp", w, h, 1.0f);
    const rg::CompiledGraph frame_a = a.compile(), frame_b = b.compile();
    host.begin();
    const uint64_t first = executor.record(frame_a, host.cmd);
    executor.record(frame_b, host.cmd);
    try {
        executor.record(frame_a, host.cmd);  // the first frame's slot, never reported
        FAIL() << "a slot still in use was recorded into";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("completed(" + std::to_string(first) + ")"), std::string::npos) << m;
    }
    EXPECT_THROW(executor.completed(99), Error);
    host.submit_and_wait();  // both recorded frames run; then the host reports them
    executor.completed(first);
    EXPECT_THROW(executor.completed(first), Error);  // twice
    executor.completed(first + 1);
    EXPECT_FLOAT_EQ(read_values(out_b, w, h)[5], 6.0f);
}

TEST_F(Compute, ComputeToComputeThroughAnImageAndABuffer) {
    const uint32_t w = 16, h = 16, n = w * h;
    std::vector<float> add(n);
    for (uint32_t i = 0; i < n; ++i) add[i] = float(i % 7);
    vk::Buffer add_buffer(
        context(), {n * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    vk::MemoryUsage::GpuOnly, "add"});
    vk::upload_buffer(context(), add_buffer, vk::as_bytes(add));
    vk::Buffer host(context(),
                    {n * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback, "host"});

    RenderGraph g;
    rg::ImportedBuffer add_import;
    add_import.buffer = add_buffer.handle();
    add_import.info.size = n * 4;
    auto add_handle = g.import_buffer("add", add_import);
    ImageHandle values =
        g.create_image("values", rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, w, h));
    values = g.add_node("fill", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
                  c.bind(c.compute_pipeline("tests/fill.comp"), {{0, values}});
                  c.push(FillPush{0.0f, w, h});
                  c.dispatch_threads(w, h);
              }).write(values);
    auto sum = g.create_buffer("sum", {n * 4});
    vk::Sampler sampler(context(), {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST});
    rg::NodeBuilder sum_node = g.add_node("sum", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
        c.bind(c.compute_pipeline("tests/sum.comp"),
               {{0, values, sampler.handle()}, {1, add_handle}, {2, sum}});
        struct {
            uint32_t width, count;
        } push{w, n};
        c.push(push);
        c.dispatch_threads(n);
    });
    sum_node.read(values);
    sum_node.read(add_handle);
    sum = sum_node.write(sum);
    auto dst = import_readback(g, host);
    rg::NodeBuilder copy = g.add_node("copy", rg::NodeKind::Transfer, [&](rg::NodeContext& c) {
        VkBufferCopy region{0, 0, n * 4};
        vkCmdCopyBuffer(c.cmd(), c.buffer(sum), c.buffer(dst), 1, &region);
    });
    copy.read(sum, Usage::TransferSrc);
    dst = copy.write(dst, Usage::TransferDst);
    rg::GraphExecutor executor(context(), pipelines());
    executor.run(g.compile());
    const float* out = static_cast<const float*>(host.mapped());
    for (uint32_t i = 0; i < n; ++i) ASSERT_FLOAT_EQ(out[i], float(i) + float(i % 7)) << i;
}

TEST_F(Compute, BindingAResourceWithTheWrongUsageIsAnError) {
    RenderGraph g;
    ImageHandle values = cleared_image(g, "values", 8, 8);
    // Declared as sampled, bound as a storage image.
    rg::NodeBuilder wrong = g.add_node("wrong", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
        c.bind(c.compute_pipeline("tests/fill.comp"), {{0, values}});
    });
    wrong.read(values, Usage::Sampled);
    wrong.side_effect();
    rg::GraphExecutor executor(context(), pipelines());
    expect_error(executor, g, {"'wrong'", "'values'", "storage"});
}

// Workgroup counts written by an earlier node on the device (here a transfer) drive a dispatch;
// the arguments must be declared as indirect arguments where they are used.
TEST_F(Compute, AnIndirectDispatchRunsTheWorkgroupsAnEarlierNodeCountedAndNamesAMisdeclaredBuffer) {
    for (const bool declared_indirect : {true, false}) {
        const uint32_t w = 32, h = 16;
        vk::Buffer host = readback_buffer(context(), w, h);
        RenderGraph g;
        rg::BufferHandle args = g.create_buffer("args", {16});
        // Half the rows' workgroups: the image's lower half stays as cleared.
        args = g.add_node("count", rg::NodeKind::Transfer, [&](rg::NodeContext& c) {
                    const uint32_t groups[4] = {w / 8, h / 16, 1, 0};
                    vkCmdUpdateBuffer(c.cmd(), c.buffer(args), 0, sizeof(groups), groups);
                }).write(args, Usage::TransferDst);
        ImageHandle values = cleared_image(g, "values", w, h, {{-1.0f, 0.0f, 0.0f, 0.0f}});
        rg::NodeBuilder fill = g.add_node("fill", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
            c.bind(c.compute_pipeline("tests/fill.comp"), {{0, values}});
            c.push(FillPush{0.0f, w, h});
            c.dispatch_indirect(args);
        });
        fill.read(args, declared_indirect ? Usage::IndirectBuffer : Usage::StorageRead);
        values = fill.modify(values, Usage::StorageReadWrite);
        rg::BufferHandle dst = import_readback(g, host);
        rg::NodeBuilder copy = g.add_node("copy", rg::NodeKind::Transfer, [&](rg::NodeContext& c) {
            VkBufferImageCopy region{};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {w, h, 1};
            vkCmdCopyImageToBuffer(c.cmd(), c.image(values), c.layout(values), c.buffer(dst), 1,
                                   &region);
        });
        copy.read(values, Usage::TransferSrc);
        dst = copy.write(dst, Usage::TransferDst);
        rg::GraphExecutor executor(context(), pipelines());
        if (!declared_indirect) {
            expect_error(executor, g, {"'fill'", "'args'", "IndirectBuffer"});
            continue;
        }
        executor.run(g.compile());
        const std::vector<float> out = read_values(host, w, h);
        for (uint32_t y = 0; y < h; ++y) {
            for (uint32_t x = 0; x < w; ++x) {
                const float expected = y < 8 ? float(x + w * y) : -1.0f;
                ASSERT_EQ(out[x + w * y], expected) << x << ", " << y;
            }
        }
    }
}

TEST_F(Compute, AStorageBufferLargerThanTheDeviceLetsAShaderSeeIsANamedError) {
    const VkDeviceSize limit = context().info().limits.maxStorageBufferRange;
    RenderGraph g;
    ImageHandle values = cleared_image(g, "values", 8, 8);
    auto small = g.create_buffer("small", {256});
    auto huge = g.create_buffer("huge", {limit + 4});
    vk::Sampler sampler(context(), {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST});
    rg::NodeBuilder sum = g.add_node("sum", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
        c.bind(c.compute_pipeline("tests/sum.comp"),
               {{0, values, sampler.handle()}, {1, small}, {2, huge}});
    });
    sum.read(values);
    small = sum.write(small, Usage::StorageWrite);
    huge = sum.write(huge, Usage::StorageWrite);
    sum.side_effect();
    rg::GraphExecutor executor(context(), pipelines());
    expect_error(executor, g, {"'sum'", "'huge'", "maxStorageBufferRange"});
}

// A buffer declared twice in one pass (indirect arguments and storage) binds as the declaration
// that fits the descriptor; declared only as indirect arguments it does not bind as storage.
TEST_F(Compute, ABufferBindsAsTheDeclarationThatFitsItsDescriptor) {
    for (const bool also_storage : {true, false}) {
        RenderGraph g;
        ImageHandle values = cleared_image(g, "values", 8, 8);
        auto args = g.create_buffer("args", {256});
        args = g.add_node("count", rg::NodeKind::Transfer, [&](rg::NodeContext& c) {
                    const uint32_t groups[4] = {1, 1, 1, 0};
                    vkCmdUpdateBuffer(c.cmd(), c.buffer(args), 0, sizeof(groups), groups);
                }).write(args, Usage::TransferDst);
        auto out = g.create_buffer("out", {256});
        vk::Sampler sampler(context(), {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST});
        rg::NodeBuilder sum = g.add_node("sum", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
            c.bind(c.compute_pipeline("tests/sum.comp"),
                   {{0, values, sampler.handle()}, {1, args}, {2, out}});
            struct {
                uint32_t width, count;
            } push{8, 4};
            c.push(push);
            c.dispatch_indirect(args);
        });
        sum.read(values);
        sum.read(args, Usage::IndirectBuffer);
        if (also_storage) sum.read(args, Usage::StorageRead);
        out = sum.write(out, Usage::StorageWrite);
        sum.side_effect();
        rg::GraphExecutor executor(context(), pipelines());
        if (also_storage) {
            executor.run(g.compile());
            continue;
        }
        expect_error(executor, g, {"'args'", "storage"});
    }
}

TEST_F(Compute, AMissingShaderNamesTheFoldersSearched) {
    try {
        pipelines().compute("tests/does_not_exist.comp");
        FAIL();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("tests/does_not_exist.comp.spv"), std::string::npos) << m;
        EXPECT_NE(m.find("ENGINE_SHADER_PATH"), std::string::npos) << m;
    }
}

TEST_F(Compute, ASpoiledShaderFileIsAnErrorNamingItNotACrash) {
    // ENGINE_SHADER_PATH folders take precedence over the embedded shaders: a file cut at an
    // instruction boundary parses, and lavapipe crashed reading past its end.
    const std::filesystem::path built = std::filesystem::path(ENGINE_BUILT_SHADERS) / "tests";
    std::ifstream in(built / "sum.comp.spv", std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    ASSERT_GT(bytes.size(), 100u);
    const std::filesystem::path dir = output_dir() / "spoiled_shaders";
    std::filesystem::create_directories(dir / "tests");
    // The first instructions whole (header, capabilities, the entry point...), no function end.
    size_t cut = 20;
    while (cut + 4 <= bytes.size() / 2) {
        uint32_t word = 0;
        std::memcpy(&word, bytes.data() + cut, 4);
        cut += 4 * std::max<uint32_t>(word >> 16, 1);
    }
    for (const auto& [name, size] :
         {std::pair{std::string("truncated"), cut}, std::pair{std::string("empty"), size_t(0)}}) {
        std::ofstream(dir / "tests" / "sum.comp.spv", std::ios::binary)
            .write(bytes.data(), std::streamsize(size));
        vk::ShaderLibrary library(context(), {dir});
        std::string m;
        try {
            library.get("tests/sum.comp");
        } catch (const Error& e) {
            m = e.what();
        }
        EXPECT_NE(m.find((dir / "tests" / "sum.comp.spv").string()), std::string::npos) << m;
        EXPECT_NE(m.find(name == "empty" ? "is empty" : "truncated SPIR-V"), std::string::npos)
            << name << ": " << m;
    }
}

TEST(ShaderPath, AFolderThatIsNotThereIsAnErrorNotTheEmbeddedShaders) {
    const char* before = std::getenv("ENGINE_SHADER_PATH");
    const std::string saved = before ? before : "";
    ::setenv("ENGINE_SHADER_PATH", "/no/such/shader/folder", 1);
    std::string m;
    try {
        vk::default_shader_paths();
    } catch (const Error& e) {
        m = e.what();
    }
    if (before) {
        ::setenv("ENGINE_SHADER_PATH", saved.c_str(), 1);
    } else {
        ::unsetenv("ENGINE_SHADER_PATH");
    }
    EXPECT_NE(m.find("'/no/such/shader/folder', which is not a folder"), std::string::npos) << m;
}

TEST_F(Compute, ReflectionGivesBindingsPushConstantsAndWorkgroupSize) {
    const auto& p = pipelines().compute("tests/sum.comp");
    ASSERT_EQ(p.bindings.size(), 3u);
    EXPECT_EQ(p.bindings[0].type, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
    EXPECT_EQ(p.bindings[1].type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    EXPECT_EQ(p.bindings[2].type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    EXPECT_EQ(p.push_constant_size, 8u);
    EXPECT_EQ(p.local_size, (std::array<uint32_t, 3>{64, 1, 1}));
    const auto& f = pipelines().compute("tests/fill.comp");
    EXPECT_EQ(f.bindings[0].type, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
    EXPECT_EQ(f.push_constant_size, 12u);
    EXPECT_EQ(f.local_size, (std::array<uint32_t, 3>{8, 8, 1}));
}

}  // namespace
}  // namespace eng::test
