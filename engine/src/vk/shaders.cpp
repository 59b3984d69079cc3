#include "engine/vk/shaders.hpp"

#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <unordered_map>

#include "engine/util/error.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/context.hpp"

namespace eng::vk {
namespace {

// SPIR-V opcodes, decorations and enums used by the reflection below.
enum : uint32_t {
    OpName = 5,
    OpEntryPoint = 15,
    OpExecutionMode = 16,
    OpTypeBool = 20,
    OpTypeInt = 21,
    OpTypeFloat = 22,
    OpTypeVector = 23,
    OpTypeMatrix = 24,
    OpTypeImage = 25,
    OpTypeSampler = 26,
    OpTypeSampledImage = 27,
    OpTypeArray = 28,
    OpTypeRuntimeArray = 29,
    OpTypeStruct = 30,
    OpTypePointer = 32,
    OpConstant = 43,
    OpFunction = 54,
    OpFunctionEnd = 56,
    OpVariable = 59,
    OpDecorate = 71,
    OpMemberDecorate = 72,
    OpExecutionModeId = 331,
};
enum : uint32_t {
    DecorationBlock = 2,
    DecorationBufferBlock = 3,
    DecorationArrayStride = 6,
    DecorationMatrixStride = 7,
    DecorationBinding = 33,
    DecorationDescriptorSet = 34,
    DecorationOffset = 35,
};
enum : uint32_t {
    StorageUniformConstant = 0,
    StorageUniform = 2,
    StoragePushConstant = 9,
    StorageStorageBuffer = 12,
};
enum : uint32_t { ModeLocalSize = 17, ModeLocalSizeId = 38 };

struct Type {
    uint32_t op = 0;
    std::vector<uint32_t> operands;  // words after the result id
};

VkShaderStageFlagBits stage_of(uint32_t model) {
    switch (model) {
        case 0:
            return VK_SHADER_STAGE_VERTEX_BIT;
        case 1:
            return VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
        case 2:
            return VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
        case 3:
            return VK_SHADER_STAGE_GEOMETRY_BIT;
        case 4:
            return VK_SHADER_STAGE_FRAGMENT_BIT;
        case 5:
            return VK_SHADER_STAGE_COMPUTE_BIT;
        default:
            return VK_SHADER_STAGE_ALL;
    }
}

VkImageViewType view_type_of(uint32_t dim, bool arrayed) {
    switch (dim) {
        case 0:
            return arrayed ? VK_IMAGE_VIEW_TYPE_1D_ARRAY : VK_IMAGE_VIEW_TYPE_1D;
        case 2:
            return VK_IMAGE_VIEW_TYPE_3D;
        case 3:
            return arrayed ? VK_IMAGE_VIEW_TYPE_CUBE_ARRAY : VK_IMAGE_VIEW_TYPE_CUBE;
        default:
            return arrayed ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
    }
}

}  // namespace

ShaderReflection reflect_spirv(std::span<const uint32_t> words, std::string_view what) {
    if (words.size() < 5 || words[0] != 0x07230203u) fail("'{}' is not a SPIR-V module", what);

    ShaderReflection out;
    std::unordered_map<uint32_t, Type> types;
    std::unordered_map<uint32_t, uint32_t> constants;
    std::unordered_map<uint32_t, std::string> names;
    struct Var {
        uint32_t type, storage;
    };
    std::unordered_map<uint32_t, Var> variables;
    std::unordered_map<uint32_t, uint32_t> binding_of, set_of, array_stride;
    std::unordered_map<uint32_t, bool> block, buffer_block;
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> member_offset, member_matrix_stride;
    std::array<uint32_t, 3> local_size_ids{0, 0, 0};

    auto string_at = [&](size_t at, size_t end) {
        std::string s;
        for (size_t w = at; w < end; ++w) {
            for (int b = 0; b < 4; ++b) {
                const char c = static_cast<char>((words[w] >> (8 * b)) & 0xff);
                if (c == 0) return s;
                s += c;
            }
        }
        return s;
    };

    // A module cut at an instruction boundary still parses: every function must end, or the
    // driver reads past the code (lavapipe crashed on half a resolve shader).
    int open_functions = 0, functions = 0;
    for (size_t i = 5; i < words.size();) {
        const uint32_t count = words[i] >> 16;
        const uint32_t op = words[i] & 0xffff;
        if (count == 0 || i + count > words.size()) fail("'{}': truncated SPIR-V", what);
        const uint32_t* w = &words[i];
        if (op == OpFunction) {
            if (open_functions++ > 0)
                fail("'{}': invalid SPIR-V (a function inside a function)", what);
            ++functions;
        } else if (op == OpFunctionEnd && --open_functions < 0) {
            fail("'{}': invalid SPIR-V (OpFunctionEnd without OpFunction)", what);
        }
        switch (op) {
            case OpName:
                names[w[1]] = string_at(i + 2, i + count);
                break;
            case OpEntryPoint:
                out.stage = stage_of(w[1]);
                break;
            case OpExecutionMode:
                if (w[2] == ModeLocalSize) out.local_size = {w[3], w[4], w[5]};
                break;
            case OpExecutionModeId:
                if (w[2] == ModeLocalSizeId) local_size_ids = {w[3], w[4], w[5]};
                break;
            case OpDecorate:
                if (w[2] == DecorationBinding) binding_of[w[1]] = w[3];
                if (w[2] == DecorationDescriptorSet) set_of[w[1]] = w[3];
                if (w[2] == DecorationBlock) block[w[1]] = true;
                if (w[2] == DecorationBufferBlock) buffer_block[w[1]] = true;
                if (w[2] == DecorationArrayStride) array_stride[w[1]] = w[3];
                break;
            case OpMemberDecorate:
                if (w[3] == DecorationOffset) member_offset[{w[1], w[2]}] = w[4];
                if (w[3] == DecorationMatrixStride) member_matrix_stride[{w[1], w[2]}] = w[4];
                break;
            case OpTypeBool:
            case OpTypeInt:
            case OpTypeFloat:
            case OpTypeVector:
            case OpTypeMatrix:
            case OpTypeImage:
            case OpTypeSampler:
            case OpTypeSampledImage:
            case OpTypeArray:
            case OpTypeRuntimeArray:
            case OpTypeStruct:
            case OpTypePointer:
                types[w[1]] = Type{op, std::vector<uint32_t>(w + 2, w + count)};
                break;
            case OpConstant:
                if (count >= 4) constants[w[2]] = w[3];
                break;
            case OpVariable:
                variables[w[2]] = Var{w[1], w[3]};
                break;
            default:
                break;
        }
        i += count;
    }
    if (functions == 0 || open_functions != 0) {
        fail("'{}': truncated SPIR-V ({})", what,
             functions == 0 ? "no function" : "its last function has no OpFunctionEnd");
    }
    if (local_size_ids[0]) {
        for (int k = 0; k < 3; ++k) out.local_size[k] = constants[local_size_ids[k]];
    }

    // Byte size of a type as laid out by its decorations (push-constant blocks).
    std::function<uint32_t(uint32_t)> size_of = [&](uint32_t id) -> uint32_t {
        const Type& t = types[id];
        switch (t.op) {
            case OpTypeBool:
                return 4;
            case OpTypeInt:
            case OpTypeFloat:
                return t.operands[0] / 8;
            case OpTypeVector:
                return t.operands[1] * size_of(t.operands[0]);
            case OpTypeMatrix:
                return t.operands[1] * size_of(t.operands[0]);
            case OpTypeArray: {
                const uint32_t stride =
                    array_stride.count(id) ? array_stride[id] : size_of(t.operands[0]);
                return stride * constants[t.operands[1]];
            }
            case OpTypeStruct: {
                uint32_t size = 0;
                for (uint32_t m = 0; m < t.operands.size(); ++m) {
                    uint32_t member = size_of(t.operands[m]);
                    const auto stride = member_matrix_stride.find({id, m});
                    if (stride != member_matrix_stride.end() &&
                        types[t.operands[m]].op == OpTypeMatrix) {
                        member = stride->second * types[t.operands[m]].operands[1];
                    }
                    const auto offset = member_offset.find({id, m});
                    size = std::max(size,
                                    (offset != member_offset.end() ? offset->second : 0) + member);
                }
                return size;
            }
            default:
                return 0;
        }
    };

    for (const auto& [id, var] : variables) {
        const Type& pointer = types[var.type];
        if (pointer.op != OpTypePointer) continue;
        uint32_t type_id = pointer.operands[1];
        if (var.storage == StoragePushConstant) {
            out.push_constant_size = std::max(out.push_constant_size, size_of(type_id));
            continue;
        }
        if (!binding_of.count(id)) continue;
        if (var.storage != StorageUniformConstant && var.storage != StorageUniform &&
            var.storage != StorageStorageBuffer) {
            continue;
        }
        DescriptorBinding b;
        b.set = set_of.count(id) ? set_of[id] : 0;
        b.binding = binding_of[id];
        b.name = names.count(id) ? names[id] : "";
        if (types[type_id].op == OpTypeArray) {
            b.count = constants[types[type_id].operands[1]];
            type_id = types[type_id].operands[0];
        } else if (types[type_id].op == OpTypeRuntimeArray) {
            fail("'{}': binding {} is a runtime-sized array, which push descriptors do not take",
                 what, b.binding);
        }
        const Type& t = types[type_id];
        switch (t.op) {
            case OpTypeSampledImage: {
                const Type& image = types[t.operands[0]];
                b.type = image.operands[1] == 5 ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                                : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
                b.view_type = view_type_of(image.operands[1], image.operands[3] != 0);
                break;
            }
            case OpTypeImage: {
                const bool buffer = t.operands[1] == 5;
                const bool storage = t.operands[5] == 2;
                b.type = storage ? (buffer ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                           : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
                                 : (buffer ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                           : VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE);
                b.view_type = view_type_of(t.operands[1], t.operands[3] != 0);
                break;
            }
            case OpTypeSampler:
                b.type = VK_DESCRIPTOR_TYPE_SAMPLER;
                break;
            case OpTypeStruct:
                if (var.storage == StorageStorageBuffer || buffer_block[type_id]) {
                    b.type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
                } else {
                    b.type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
                }
                break;
            default:
                continue;
        }
        out.bindings.push_back(b);
    }
    std::sort(out.bindings.begin(), out.bindings.end(),
              [](const auto& a, const auto& b) { return a.binding < b.binding; });
    return out;
}

namespace {

struct EmbeddedRegistry {
    std::mutex mutex;
    std::map<std::string, std::span<const uint32_t>, std::less<>> shaders;
};

EmbeddedRegistry& embedded_registry() {
    static EmbeddedRegistry registry;
    return registry;
}

std::span<const uint32_t> find_embedded(std::string_view name) {
    EmbeddedRegistry& r = embedded_registry();
    const std::lock_guard lock(r.mutex);
    const auto it = r.shaders.find(name);
    return it == r.shaders.end() ? std::span<const uint32_t>() : it->second;
}

}  // namespace

void register_embedded_shaders(std::span<const EmbeddedShader> shaders) {
    EmbeddedRegistry& r = embedded_registry();
    const std::lock_guard lock(r.mutex);
    for (const EmbeddedShader& s : shaders) {
        const auto [it, added] = r.shaders.emplace(std::string(s.name), s.words);
        if (!added && it->second.data() != s.words.data()) {
            fail(
                "two libraries embed a shader named '{}'; each shader name must belong to one "
                "library (cmake/EngineShaders.cmake)",
                s.name);
        }
    }
}

std::vector<std::filesystem::path> default_shader_paths() {
    std::vector<std::filesystem::path> paths;
    if (const char* env = std::getenv("ENGINE_SHADER_PATH")) {
        std::string_view s(env);
        while (!s.empty()) {
            const size_t colon = s.find(':');
            const std::string_view part = s.substr(0, colon);
            // A mistyped folder would silently mean the embedded shaders.
            if (!part.empty() && !std::filesystem::is_directory(part)) {
                fail("ENGINE_SHADER_PATH names '{}', which is not a folder", part);
            }
            if (!part.empty()) paths.emplace_back(part);
            if (colon == std::string_view::npos) break;
            s.remove_prefix(colon + 1);
        }
    }
    return paths;
}

ShaderLibrary::ShaderLibrary(Context& context, std::vector<std::filesystem::path> search)
    : context_(context), search_(std::move(search)) {}

ShaderLibrary::~ShaderLibrary() {
    for (auto& [name, module] : modules_) {
        vkDestroyShaderModule(context_.device(), module->module, nullptr);
    }
}

namespace {

std::vector<uint32_t> read_spirv_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const auto size = static_cast<size_t>(in.tellg());
    if (!in || size % 4 != 0) fail("shader file {} is unreadable or not SPIR-V", path.string());
    if (size == 0) fail("shader file {} is empty, not SPIR-V", path.string());
    std::vector<uint32_t> words(size / 4);
    in.seekg(0);
    in.read(reinterpret_cast<char*>(words.data()), static_cast<std::streamsize>(size));
    return words;
}

}  // namespace

const ShaderModule& ShaderLibrary::get(std::string_view name) {
    if (auto it = modules_.find(name); it != modules_.end()) return *it->second;
    auto module = std::make_unique<ShaderModule>();
    module->name = std::string(name);

    const std::string file = std::string(name) + ".spv";
    std::vector<uint32_t> from_file;
    std::span<const uint32_t> words;
    for (const auto& dir : search_) {
        const auto path = dir / file;
        if (std::filesystem::is_regular_file(path)) {
            from_file = read_spirv_file(path);
            words = from_file;
            module->origin = path.string();
            break;
        }
    }
    if (module->origin.empty()) {
        words = find_embedded(name);
        module->origin = "embedded";
    }
    if (words.empty()) {
        std::string searched;
        for (const auto& dir : search_) searched += "\n  " + dir.string();
        fail(
            "shader '{}' not found: no library registered it (the module that owns it registers "
            "its embedded SPIR-V when it is created), and no {} in the ENGINE_SHADER_PATH "
            "folders:{}",
            name, file, searched.empty() ? std::string(" (none set)") : searched);
    }

    try {
        module->reflection = reflect_spirv(words, module->origin + " (" + module->name + ")");
    } catch (const Error& e) {
        if (from_file.empty()) throw;
        fail("{}; rebuild that file, or take it out of ENGINE_SHADER_PATH", e.what());
    }
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = words.size_bytes();
    info.pCode = words.data();
    ENG_VK_CHECK_NAMED(vkCreateShaderModule(context_.device(), &info, nullptr, &module->module),
                       module->name);
    context_.name(module->module, module->name);
    return *modules_.emplace(module->name, std::move(module)).first->second;
}

}  // namespace eng::vk
