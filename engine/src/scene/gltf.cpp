#include "engine/scene/gltf.hpp"

#include <stb_image.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string_view>
#include <utility>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "engine/util/error.hpp"
#include "gltf_json.hpp"

namespace eng::scene {
namespace {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little,
              "glTF binary data is little-endian and is read with memcpy");

constexpr uint32_t kGlbMagic = 0x46546C67u;   // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534Au;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942u;   // "BIN\0"
constexpr size_t kGlbHeaderSize = 12;
constexpr size_t kChunkHeaderSize = 8;
constexpr const char* kLightsExtension = "KHR_lights_punctual";
// The Blender exporter (and the KHR_lights_punctual photometric convention) writes lux as
// 683 lm/W times the irradiance in W/m^2.
constexpr double kLuxPerWatt = 683.0;
// The depth range a camera may ask for: with a standard (not reversed) float depth buffer the
// positions reconstructed from depth fall apart beyond it.
constexpr double kMaxDepthRatio = 1.0e6;

uint32_t read_u32(const std::vector<unsigned char>& bytes, size_t offset) {
    uint32_t value = 0;
    std::memcpy(&value, bytes.data() + offset, sizeof value);
    return value;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// tinygltf's messages end in newlines and sometimes span several lines.
std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) lines.push_back(std::move(line));
        start = end + 1;
    }
    return lines;
}

std::string join(const std::vector<std::string>& parts, std::string_view separator) {
    std::string out;
    for (size_t i = 0; i < parts.size(); ++i) {
        if (i) out += separator;
        out += parts[i];
    }
    return out;
}

// Decoding is deferred until a material needs the image: tinygltf would otherwise decode every
// image (and fail the whole load on one it cannot decode), and for images stored in a buffer view
// it hands over a pointer it has not bounds-checked. URI images arrive here already read.
bool keep_image_bytes(tinygltf::Image* image, const int /*index*/, std::string* /*err*/,
                      std::string* /*warn*/, int /*req_width*/, int /*req_height*/,
                      const unsigned char* bytes, int size, void* /*user*/) {
    if (image->bufferView >= 0) return true;
    if (bytes && size > 0) image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

// Why a file could not be read, and whether a missing texture image may go on without it
// (`fatal` false: only "not found") or the load must stop (everything else).
struct ReadProblem {
    std::string what;
    bool fatal = true;
};

// Reads `path` whole if it is a regular file of at most `*budget` bytes, and takes its size off
// the budget. Directories, devices and FIFOs are refused before they are opened, so /dev/zero
// or a pipe cannot make the load read forever or block.
std::optional<ReadProblem> read_regular_file(const fs::path& path, uint64_t* budget,
                                             std::vector<unsigned char>& out) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) return ReadProblem{"not found", false};
    if (fs::is_directory(status)) return ReadProblem{"is a directory, not a file"};
    if (!fs::is_regular_file(status)) {
        return ReadProblem{"is not a regular file (a device, FIFO or socket), which is not read"};
    }
    const uintmax_t size = fs::file_size(path, ec);
    if (ec) return ReadProblem{fmt::format("cannot read its size ({})", ec.message())};
    if (size > *budget) {
        return ReadProblem{
            fmt::format("is {} bytes, more than the {} bytes left of the load's budget "
                        "(LoadOptions::max_bytes)",
                        size, *budget)};
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return ReadProblem{"cannot be opened for reading"};
    out.resize(size_t(size));
    in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size));
    if (in.gcount() != std::streamsize(size)) {
        return ReadProblem{fmt::format("read error after {} of {} bytes", in.gcount(), size)};
    }
    *budget -= size;
    return std::nullopt;
}

// tinygltf reads buffer and image URIs through these callbacks. Every candidate "exists", so
// tinygltf takes the path next to the asset (it would otherwise retry from the working
// directory), and the read applies the engine's rules: inside the asset's folder, a regular
// file, within the budget. A rule broken is `fatal`: the loader stops with it, even where
// tinygltf would only warn (an image).
struct UriReader {
    fs::path folder;       // the asset's folder, canonical
    std::string base_dir;  // what tinygltf joins URIs to
    bool allow_external = false;
    uint64_t* budget = nullptr;
    std::optional<std::string> fatal;

    static bool exists(const std::string&, void*) { return true; }
    static std::string expand(const std::string& path, void*) { return path; }
    static bool write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
        return false;
    }
    static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
        auto& self = *static_cast<UriReader*>(user);
        const std::string uri =
            path.starts_with(self.base_dir + "/") ? path.substr(self.base_dir.size() + 1) : path;
        const fs::path file(path);
        // tinygltf joins a URL to the folder like a relative path ("<folder>/http://...").
        if (const size_t scheme = uri.find("://");
            scheme != std::string::npos && scheme > 0 &&
            std::all_of(uri.begin(), uri.begin() + long(scheme), [](char c) {
                return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' ||
                       c == '.';
            })) {
            self.fatal = fmt::format(
                "the URI '{}' is a URL; only files next to the asset (relative paths) and data: "
                "URIs are supported",
                uri);
            *err = *self.fatal;
            return false;
        }
        if (!self.allow_external) {
            std::error_code ec;
            fs::path resolved = fs::weakly_canonical(file, ec);
            if (ec) resolved = fs::absolute(file).lexically_normal();
            const fs::path relative = resolved.lexically_relative(self.folder);
            if (relative.empty() || *relative.begin() == "..") {
                self.fatal = fmt::format(
                    "the URI '{}' resolves to {}, outside the asset's folder {}; a glTF may only "
                    "name files in its own folder (LoadOptions::allow_external_uris, or "
                    "--allow-external-uris, lifts this)",
                    uri, resolved.string(), self.folder.string());
                *err = *self.fatal;
                return false;
            }
        }
        const std::optional<ReadProblem> problem = read_regular_file(file, self.budget, *out);
        if (!problem) return true;
        *err = problem->what;
        if (problem->fatal) self.fatal = fmt::format("the URI '{}' {}", uri, problem->what);
        return false;
    }
};

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

size_t component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

const char* component_name(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return "FLOAT";
        default:
            return "an invalid component type";
    }
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        case TINYGLTF_TYPE_MAT2:
            return 4;
        case TINYGLTF_TYPE_MAT3:
            return 9;
        case TINYGLTF_TYPE_MAT4:
            return 16;
        default:
            return 0;
    }
}

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "an invalid type";
    }
}

float read_component(const unsigned char* p, int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return static_cast<float>(p[0]) / 255.0f;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t u;
            std::memcpy(&u, p, 2);
            return static_cast<float>(u) / 65535.0f;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t i;
            std::memcpy(&i, p, 1);
            return std::max(static_cast<float>(i) / 127.0f, -1.0f);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t i;
            std::memcpy(&i, p, 2);
            return std::max(static_cast<float>(i) / 32767.0f, -1.0f);
        }
        default:
            return 0.0f;
    }
}

// A validated accessor: `count` elements of `components` values each, element i at
// data + i * stride, every byte of which lies inside its buffer.
struct AccessorView {
    int index = -1;
    const unsigned char* data = nullptr;
    size_t stride = 0;
    size_t count = 0;
    int component_type = 0;
    int components = 0;

    const unsigned char* element(size_t i) const { return data + i * stride; }
    float component(size_t i, int c) const {
        return read_component(element(i) + size_t(c) * component_size(component_type),
                              component_type);
    }
    uint32_t index_value(size_t i) const {
        const unsigned char* p = element(i);
        switch (component_type) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return p[0];
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                uint16_t u;
                std::memcpy(&u, p, 2);
                return u;
            }
            default: {
                uint32_t u;
                std::memcpy(&u, p, 4);
                return u;
            }
        }
    }
};

// The normal matrix of `m` (the inverse-transpose) up to a positive factor: the cofactor matrix
// stays defined for singular transforms, and multiplying by the determinant's sign undoes the
// flip the cofactors carry under mirroring.
glm::dmat3 normal_matrix(const glm::dmat3& m) {
    glm::dmat3 c(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
    return glm::determinant(m) < 0.0 ? -c : c;
}

class Loader {
public:
    // Reads `path`, or takes `contents` as its bytes when given (URIs still resolve next to
    // `path`).
    Loader(const fs::path& path, const LoadOptions& options, std::span<const uint8_t> contents = {},
           bool in_memory = false)
        : path_(path)
        , options_(options)
        , budget_(options.max_bytes)
        , contents_(contents)
        , in_memory_(in_memory) {}

    Scene load() {
        parse();
        check_asset();
        scene_.name = path_.stem().string();
        scene_.source = path_;
        scene_.meshes.reserve(model_.meshes.size());
        for (size_t i = 0; i < model_.meshes.size(); ++i) {
            const tinygltf::Mesh& mesh = model_.meshes[i];
            scene_.meshes.push_back(
                {mesh_name(static_cast<int>(i)), static_cast<uint32_t>(mesh.primitives.size())});
        }
        convert_materials();
        traverse();
        if (scene_.draws.empty()) {
            std::vector<std::string> skipped;
            for (const std::string& w : scene_.warnings) {
                if (w.starts_with("mesh ") && w.ends_with("skipped")) skipped.push_back(w);
            }
            error("the scene has no triangles to render ({})",
                  skipped.empty() ? std::string("no node of the scene has a mesh")
                                  : join(skipped, "; "));
        }
        check_extent();
        return std::move(scene_);
    }

private:
    template <typename... Args>
    [[noreturn]] void error(fmt::format_string<Args...> format, Args&&... args) const {
        fail("{}: {}", path_.string(), fmt::format(format, std::forward<Args>(args)...));
    }

    template <typename... Args>
    void warn(fmt::format_string<Args...> format, Args&&... args) {
        scene_.warnings.push_back(fmt::format(format, std::forward<Args>(args)...));
    }

    // --- file and container ------------------------------------------------------------------

    std::vector<unsigned char> read_file() {
        std::vector<unsigned char> bytes;
        if (const auto problem = read_regular_file(path_, &budget_, bytes)) {
            if (problem->what == "not found") error("file not found");
            error("{}", problem->what);
        }
        return bytes;
    }

    // The checks tinygltf lacks, on the JSON text (the whole .gltf, or the .glb's JSON chunk).
    void check_json(std::string_view text) {
        const size_t depth = detail::json_depth(text, options_.max_json_depth);
        if (depth > options_.max_json_depth) {
            error(
                "the JSON nests arrays and objects deeper than {} levels (LoadOptions::"
                "max_json_depth); a glTF needs about 8",
                options_.max_json_depth);
        }
        nlohmann::json root;
        try {
            root = nlohmann::json::parse(text.begin(), text.end());
        } catch (const nlohmann::json::exception& e) {
            error("invalid JSON: {}", e.what());
        }
        const detail::JsonCheck check = detail::check_gltf_json(root);
        if (check.error) error("{}", *check.error);
        for (const std::string& d : check.dangling) {
            dangling_.push_back(d + " (not used by what the engine loads)");
        }
    }

    // Checks the GLB header and chunk table before tinygltf sees it: tinygltf 2.7 checks the BIN
    // chunk's length without its 8-byte header and gives the same terse message for every
    // problem. Returns the byte length to hand over (the header's, which may be shorter than the
    // file).
    uint32_t check_glb(const std::vector<unsigned char>& bytes) const {
        const size_t size = bytes.size();
        if (size < kGlbHeaderSize) {
            error("truncated .glb: {} bytes, shorter than the 12-byte GLB header", size);
        }
        if (read_u32(bytes, 0) != kGlbMagic) {
            error("not a binary glTF: the .glb does not start with the magic 'glTF'");
        }
        const uint32_t version = read_u32(bytes, 4);
        if (version != 2) error("GLB container version {} is not supported (expected 2)", version);
        const uint32_t length = read_u32(bytes, 8);
        if (length > size) {
            error("truncated .glb: the header declares {} bytes but the file has {}", length, size);
        }
        if (length < kGlbHeaderSize + kChunkHeaderSize) {
            error("truncated .glb: {} bytes leave no room for the JSON chunk header", length);
        }
        const uint32_t json_length = read_u32(bytes, 12);
        const uint32_t json_type = read_u32(bytes, 16);
        if (json_type != kChunkJson) {
            error("invalid .glb: the first chunk (at byte 12) has type 0x{:08x}, expected JSON",
                  json_type);
        }
        const uint64_t json_end = uint64_t(kGlbHeaderSize + kChunkHeaderSize) + json_length;
        if (json_length == 0) error("invalid .glb: the JSON chunk is empty");
        if (json_end > length) {
            error(
                "truncated .glb: the JSON chunk (at byte 20, {} bytes) ends at byte {}, past "
                "the end of the {}-byte file",
                json_length, json_end, length);
        }
        if (json_end < length) {
            if (json_end + kChunkHeaderSize > length) {
                error("truncated .glb: {} bytes after the JSON chunk, too few for a chunk header",
                      length - json_end);
            }
            const uint32_t bin_length = read_u32(bytes, size_t(json_end));
            const uint32_t bin_type = read_u32(bytes, size_t(json_end) + 4);
            if (bin_type != kChunkBin) {
                error("invalid .glb: the second chunk (at byte {}) has type 0x{:08x}, expected BIN",
                      json_end, bin_type);
            }
            const uint64_t bin_end = json_end + kChunkHeaderSize + bin_length;
            if (bin_end > length) {
                error(
                    "truncated .glb: the BIN chunk (at byte {}, {} bytes) ends at byte {}, past "
                    "the end of the {}-byte file",
                    json_end, bin_length, bin_end, length);
            }
        }
        return length;
    }

    void parse() {
        std::vector<unsigned char> bytes;
        if (in_memory_) {
            if (contents_.size() > budget_) {
                error("is {} bytes, more than the load's budget of {} (LoadOptions::max_bytes)",
                      contents_.size(), budget_);
            }
            bytes.assign(contents_.begin(), contents_.end());
            budget_ -= contents_.size();
        } else {
            bytes = read_file();
        }
        if (bytes.empty()) error("the file is empty");
        if (bytes.size() > std::numeric_limits<unsigned int>::max()) {
            error("the file is larger than 4 GiB");
        }
        const bool binary = (bytes.size() >= 4 && read_u32(bytes, 0) == kGlbMagic) ||
                            lower(path_.extension().string()) == ".glb";
        const uint32_t length = binary ? check_glb(bytes) : static_cast<uint32_t>(bytes.size());
        const auto* text = reinterpret_cast<const char*>(bytes.data());
        check_json(binary ? std::string_view(text + kGlbHeaderSize + kChunkHeaderSize,
                                             read_u32(bytes, kGlbHeaderSize))
                          : std::string_view(text, length));

        tinygltf::TinyGLTF gltf;
        gltf.SetImageLoader(&keep_image_bytes, nullptr);
        std::string base_dir = path_.parent_path().string();
        if (base_dir.empty()) base_dir = ".";
        UriReader uris;
        std::error_code ec;
        uris.folder = fs::weakly_canonical(fs::absolute(base_dir), ec);
        if (ec) uris.folder = fs::absolute(base_dir).lexically_normal();
        uris.base_dir = base_dir;
        uris.allow_external = options_.allow_external_uris;
        uris.budget = &budget_;
        gltf.SetFsCallbacks(
            {&UriReader::exists, &UriReader::expand, &UriReader::read, &UriReader::write, &uris});
        std::string err, warnings;
        bool ok = false;
        try {
            ok = binary ? gltf.LoadBinaryFromMemory(&model_, &err, &warnings, bytes.data(), length,
                                                    base_dir)
                        : gltf.LoadASCIIFromString(&model_, &err, &warnings,
                                                   reinterpret_cast<const char*>(bytes.data()),
                                                   length, base_dir);
        } catch (const std::exception& e) {
            ok = false;
            err = e.what();
        }
        if (uris.fatal) error("{}", *uris.fatal);
        if (!ok) {
            const std::string message = join(split_lines(err), "; ");
            const bool json = lower(message).find("json") != std::string::npos;
            error("{}: {}", json ? "invalid JSON" : "invalid glTF",
                  message.empty() ? std::string("tinygltf gave no reason") : message);
        }
        for (const std::string& line : split_lines(warnings)) warn("tinygltf: {}", line);
        for (std::string& d : dangling_) scene_.warnings.push_back(std::move(d));
    }

    void check_asset() const {
        if (!model_.asset.version.starts_with("2.")) {
            error("glTF version '{}' is not supported (expected 2.x)", model_.asset.version);
        }
        for (const std::string& extension : model_.extensionsRequired) {
            if (extension != kLightsExtension) {
                error("requires the extension '{}', which is not supported (supported: {})",
                      extension, kLightsExtension);
            }
        }
    }

    // --- accessors ---------------------------------------------------------------------------

    // Validates accessor `index` for `role` (e.g. "mesh 'box' (0) primitive 1 POSITION") and
    // returns a view that can be read without further checks.
    AccessorView accessor(int index, const std::string& role, int type,
                          std::initializer_list<int> component_types) const {
        const int n_accessors = static_cast<int>(model_.accessors.size());
        if (index < 0 || index >= n_accessors) {
            error("{}: accessor {} does not exist (the file has {} accessors)", role, index,
                  n_accessors);
        }
        const tinygltf::Accessor& a = model_.accessors[size_t(index)];
        const std::string where = fmt::format("{}: accessor {}", role, index);
        if (a.sparse.isSparse) error("{} is sparse, which is not supported", where);
        if (a.type != type) {
            error("{} has type {}, expected {}", where, type_name(a.type), type_name(type));
        }
        if (std::find(component_types.begin(), component_types.end(), a.componentType) ==
            component_types.end()) {
            std::vector<std::string> allowed;
            for (int t : component_types) allowed.emplace_back(component_name(t));
            error("{} has component type {} ({}), expected {}", where,
                  component_name(a.componentType), a.componentType, join(allowed, " or "));
        }
        AccessorView view;
        view.index = index;
        view.count = a.count;
        view.component_type = a.componentType;
        view.components = component_count(a.type);
        const size_t element_size = component_size(a.componentType) * size_t(view.components);

        const int n_views = static_cast<int>(model_.bufferViews.size());
        if (a.bufferView < 0) {
            error("{} has no bufferView (zero-filled accessors are not supported)", where);
        }
        if (a.bufferView >= n_views) {
            error("{} refers to bufferView {}, but the file has {} buffer views", where,
                  a.bufferView, n_views);
        }
        const tinygltf::BufferView& bv = model_.bufferViews[size_t(a.bufferView)];
        const int n_buffers = static_cast<int>(model_.buffers.size());
        if (bv.buffer < 0 || bv.buffer >= n_buffers) {
            error("{}: bufferView {} refers to buffer {}, but the file has {} buffers", where,
                  a.bufferView, bv.buffer, n_buffers);
        }
        const tinygltf::Buffer& buffer = model_.buffers[size_t(bv.buffer)];
        const size_t buffer_size = buffer.data.size();
        if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset) {
            error(
                "{}: bufferView {} (bytes {} to {}) is out of bounds of buffer {}, which has {} "
                "bytes",
                where, a.bufferView, bv.byteOffset, uint64_t(bv.byteOffset) + bv.byteLength,
                bv.buffer, buffer_size);
        }
        view.stride = bv.byteStride ? bv.byteStride : element_size;
        if (view.stride < element_size) {
            error("{}: bufferView {} has byteStride {}, smaller than the {}-byte element", where,
                  a.bufferView, bv.byteStride, element_size);
        }
        if (a.count > 0) {
            // byteOffset + stride * (count - 1) + element_size <= byteLength, without overflow.
            const size_t length = bv.byteLength;
            const bool fits = a.byteOffset <= length && element_size <= length - a.byteOffset &&
                              (a.count - 1) <= (length - a.byteOffset - element_size) / view.stride;
            if (!fits) {
                error(
                    "{} is out of bounds: {} elements of {} bytes (stride {}) from byteOffset {} "
                    "do not fit in bufferView {} ({} bytes)",
                    where, a.count, element_size, view.stride, a.byteOffset, a.bufferView, length);
            }
        }
        view.data = buffer.data.data() + bv.byteOffset + a.byteOffset;
        return view;
    }

    // --- materials and textures --------------------------------------------------------------

    std::string mesh_name(int index) const {
        const std::string& name = model_.meshes[size_t(index)].name;
        return name.empty() ? fmt::format("mesh {}", index) : name;
    }

    glm::vec3 factor3(const std::vector<double>& v, glm::vec3 fallback, const std::string& where,
                      const char* what) const {
        if (v.empty()) return fallback;
        if (v.size() != 3) error("{}: {} has {} values, expected 3", where, what, v.size());
        const glm::dvec3 d(v[0], v[1], v[2]);
        if (!finite(d)) error("{}: {} is not finite", where, what);
        return glm::vec3(d);
    }

    void convert_materials() {
        for (size_t i = 0; i < model_.materials.size(); ++i) {
            const tinygltf::Material& m = model_.materials[i];
            Material out;
            out.name = m.name.empty() ? fmt::format("material {}", i) : m.name;
            const std::string where = fmt::format("material '{}' ({})", out.name, i);
            const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
            if (!pbr.baseColorFactor.empty()) {
                const auto& f = pbr.baseColorFactor;
                if (f.size() != 4) {
                    error("{}: baseColorFactor has {} values, expected 4", where, f.size());
                }
                const glm::dvec4 d(f[0], f[1], f[2], f[3]);
                if (!finite(glm::dvec3(d)) || !std::isfinite(d.w)) {
                    error("{}: baseColorFactor is not finite", where);
                }
                // glTF's range: a reflectance above 1 would create light, below 0 absorb it twice.
                if (std::min({d.r, d.g, d.b, d.a}) < 0.0 || std::max({d.r, d.g, d.b, d.a}) > 1.0) {
                    error("{}: baseColorFactor ({}, {}, {}, {}) is not in [0, 1]", where, d.r, d.g,
                          d.b, d.a);
                }
                out.base_color = glm::vec4(d);
            }
            if (!std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor)) {
                error("{}: metallicFactor or roughnessFactor is not finite", where);
            }
            for (const auto& [name, value] : {std::pair{"metallicFactor", pbr.metallicFactor},
                                              std::pair{"roughnessFactor", pbr.roughnessFactor}}) {
                if (value < 0.0 || value > 1.0)
                    error("{}: {} {} is not in [0, 1]", where, name, value);
            }
            if (m.alphaMode != "OPAQUE" && m.alphaMode != "MASK" && m.alphaMode != "BLEND") {
                error("{}: alphaMode '{}' is none of OPAQUE, MASK and BLEND", where, m.alphaMode);
            }
            if (m.alphaMode != "OPAQUE") {
                warn(
                    "{}: alphaMode {} is drawn OPAQUE (the renderer has no alpha: cut-outs and "
                    "glass show, cast shadows and bounce light as solid surfaces)",
                    where, m.alphaMode);
            }
            out.metallic = static_cast<float>(pbr.metallicFactor);
            out.roughness = static_cast<float>(pbr.roughnessFactor);
            out.emissive = factor3(m.emissiveFactor, glm::vec3(0.0f), where, "emissiveFactor");
            // Above 1 is accepted (radiance as written: nvpro's Cornell box has 3), within what
            // the 16-bit HDR targets hold, as with emissiveStrength below.
            if (std::min({out.emissive.r, out.emissive.g, out.emissive.b}) < 0.0f ||
                std::max({out.emissive.r, out.emissive.g, out.emissive.b}) > kMaxEmission) {
                error("{}: emissiveFactor ({}, {}, {}) is not in [0, {}] (the 16-bit HDR targets)",
                      where, out.emissive.r, out.emissive.g, out.emissive.b, kMaxEmission);
            }
            if (auto it = m.extensions.find("KHR_materials_emissive_strength");
                it != m.extensions.end() && it->second.IsObject() &&
                it->second.Has("emissiveStrength") &&
                it->second.Get("emissiveStrength").IsNumber()) {
                const double strength = it->second.Get("emissiveStrength").GetNumberAsDouble();
                if (!(strength >= 0.0)) {
                    error("{}: emissiveStrength {} is not a non-negative number", where, strength);
                }
                const glm::dvec3 emission = glm::dvec3(out.emissive) * strength;
                if (std::max({emission.r, emission.g, emission.b}) > double(kMaxEmission)) {
                    error(
                        "{}: emissiveFactor times emissiveStrength {} is more than the {} the "
                        "16-bit HDR targets hold",
                        where, strength, kMaxEmission);
                }
                out.emissive = glm::vec3(emission);
            }
            if (auto it = m.extensions.find("KHR_materials_diffuse_transmission");
                it != m.extensions.end() && it->second.IsObject()) {
                const tinygltf::Value& x = it->second;
                if (x.Has("diffuseTransmissionFactor")) {
                    const double t = x.Get("diffuseTransmissionFactor").GetNumberAsDouble();
                    if (!(t >= 0.0 && t <= 1.0)) {
                        error("{}: diffuseTransmissionFactor {} is not in [0, 1]", where, t);
                    }
                    out.transmission = float(t);
                }
                if (x.Has("diffuseTransmissionColorFactor")) {
                    const tinygltf::Value& c = x.Get("diffuseTransmissionColorFactor");
                    std::vector<double> v;
                    for (size_t k = 0; k < c.ArrayLen(); ++k) {
                        v.push_back(c.Get(int(k)).GetNumberAsDouble());
                    }
                    out.transmission_color =
                        factor3(v, glm::vec3(1.0f), where, "diffuseTransmissionColorFactor");
                    const glm::vec3 tc = out.transmission_color;
                    if (std::min({tc.r, tc.g, tc.b}) < 0.0f ||
                        std::max({tc.r, tc.g, tc.b}) > 1.0f) {
                        error("{}: diffuseTransmissionColorFactor is not in [0, 1]", where);
                    }
                }
                for (const char* texture :
                     {"diffuseTransmissionTexture", "diffuseTransmissionColorTexture"}) {
                    if (x.Has(texture)) {
                        warn(
                            "{}: KHR_materials_diffuse_transmission's {} is not loaded; using "
                            "the factors",
                            where, texture);
                    }
                }
            }
            if (pbr.baseColorTexture.index >= 0) {
                out.base_color_texture =
                    texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, where,
                            "baseColorTexture", "baseColorFactor");
            }
            // A texture multiplies the factor; without the factor nothing emits.
            if (m.emissiveTexture.index >= 0 && out.emissive != glm::vec3(0.0f)) {
                out.emissive_texture = texture(m.emissiveTexture.index, m.emissiveTexture.texCoord,
                                               where, "emissiveTexture", "emissiveFactor");
            }
            scene_.materials.push_back(std::move(out));
        }
    }

    // The texture a material's `slot` (baseColorTexture, emissiveTexture) names, decoded, or -1
    // where it cannot be read: a warning, and the material uses its `factor` alone.
    int32_t texture(int index, int tex_coord, const std::string& where, const char* slot,
                    const char* factor) {
        const int n_textures = static_cast<int>(model_.textures.size());
        if (index >= n_textures) {
            error("{}: {} refers to texture {}, but the file has {} textures", where, slot, index,
                  n_textures);
        }
        if (tex_coord != 0) {
            warn("{}: {} uses TEXCOORD_{}, only TEXCOORD_0 is loaded; using TEXCOORD_0", where,
                 slot, tex_coord);
        }
        const tinygltf::Texture& t = model_.textures[size_t(index)];
        const int n_images = static_cast<int>(model_.images.size());
        if (t.source < 0) {
            warn(
                "{}: texture {} has no image source (only core glTF images are supported); "
                "using the {} alone",
                where, index, factor);
            return -1;
        }
        if (t.source >= n_images) {
            error("{}: texture {} refers to image {}, but the file has {} images", where, index,
                  t.source, n_images);
        }
        if (auto it = image_textures_.find(t.source); it != image_textures_.end()) {
            return it->second;
        }
        const int32_t result = decode_image(t.source, where, factor);
        image_textures_[t.source] = result;
        return result;
    }

    int32_t decode_image(int index, const std::string& where, const char* factor) {
        const tinygltf::Image& image = model_.images[size_t(index)];
        const std::string label = image.uri.empty() || image.uri.starts_with("data:")
                                      ? fmt::format("image {}", index)
                                      : fmt::format("image {} ('{}')", index, image.uri);
        const unsigned char* bytes = nullptr;
        size_t size = 0;
        if (image.bufferView >= 0) {
            const int n_views = static_cast<int>(model_.bufferViews.size());
            if (image.bufferView >= n_views) {
                error("{}: {} refers to bufferView {}, but the file has {} buffer views", where,
                      label, image.bufferView, n_views);
            }
            const tinygltf::BufferView& bv = model_.bufferViews[size_t(image.bufferView)];
            if (bv.buffer < 0 || size_t(bv.buffer) >= model_.buffers.size()) {
                error("{}: {}: bufferView {} refers to buffer {}, which does not exist", where,
                      label, image.bufferView, bv.buffer);
            }
            const auto& data = model_.buffers[size_t(bv.buffer)].data;
            if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset) {
                error("{}: {}: bufferView {} is out of bounds of buffer {} ({} bytes)", where,
                      label, image.bufferView, bv.buffer, data.size());
            }
            bytes = data.data() + bv.byteOffset;
            size = bv.byteLength;
        } else {
            bytes = image.image.data();
            size = image.image.size();
        }
        // A missing or broken image loses only the texture, so the rest of the file stays usable.
        if (size == 0) {
            warn("{}: {} could not be read (missing file?); using the {} alone", where, label,
                 factor);
            return -1;
        }
        if (size > size_t(INT_MAX)) {
            warn("{}: {} is too large to decode; using the {} alone", where, label, factor);
            return -1;
        }
        int width = 0, height = 0, channels = 0;
        // The header first: a small file may decode to gigabytes.
        if (stbi_info_from_memory(bytes, static_cast<int>(size), &width, &height, &channels) &&
            uint64_t(width) * uint64_t(height) > options_.max_image_pixels) {
            error(
                "{}: {} is {} x {} pixels, more than the {} pixels one image may have "
                "(LoadOptions::max_image_pixels); downscale it",
                where, label, width, height, options_.max_image_pixels);
        }
        stbi_uc* pixels =
            stbi_load_from_memory(bytes, static_cast<int>(size), &width, &height, &channels, 4);
        if (!pixels) {
            warn("{}: {} could not be decoded ({}); using the {} alone", where, label, factor,
                 stbi_failure_reason() ? stbi_failure_reason() : "unknown reason");
            return -1;
        }
        Texture tex;
        tex.name = !image.name.empty() ? image.name : label;
        tex.width = static_cast<uint32_t>(width);
        tex.height = static_cast<uint32_t>(height);
        tex.rgba8.assign(pixels, pixels + size_t(width) * size_t(height) * 4);
        tex.srgb = true;
        stbi_image_free(pixels);
        scene_.textures.push_back(std::move(tex));
        return static_cast<int32_t>(scene_.textures.size() - 1);
    }

    uint32_t default_material() {
        if (!default_material_) {
            Material m;
            m.name = "default";
            scene_.materials.push_back(m);
            default_material_ = static_cast<uint32_t>(scene_.materials.size() - 1);
        }
        return *default_material_;
    }

    // --- nodes -------------------------------------------------------------------------------

    std::string node_label(int index) const {
        const std::string& name = model_.nodes[size_t(index)].name;
        return name.empty() ? fmt::format("node {}", index)
                            : fmt::format("node {} ('{}')", index, name);
    }

    glm::dmat4 local_transform(int index) const {
        const tinygltf::Node& node = model_.nodes[size_t(index)];
        glm::dmat4 m(1.0);
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16) {
                error("{}: matrix has {} values, expected 16", node_label(index),
                      node.matrix.size());
            }
            m = glm::make_mat4(node.matrix.data());
        } else {
            auto check = [&](const std::vector<double>& v, size_t n, const char* what) {
                if (!v.empty() && v.size() != n) {
                    error("{}: {} has {} values, expected {}", node_label(index), what, v.size(),
                          n);
                }
            };
            check(node.translation, 3, "translation");
            check(node.rotation, 4, "rotation");
            check(node.scale, 3, "scale");
            if (!node.translation.empty()) {
                m = glm::translate(m, glm::make_vec3(node.translation.data()));
            }
            if (!node.rotation.empty()) {
                const auto& r = node.rotation;
                glm::dquat q(r[3], r[0], r[1], r[2]);  // glTF stores x, y, z, w
                const double len = glm::length(q);
                if (!(len > 1e-12) || !std::isfinite(len)) {
                    error("{}: rotation quaternion has length {}", node_label(index), len);
                }
                m = m * glm::mat4_cast(q / len);
            }
            if (!node.scale.empty()) m = glm::scale(m, glm::make_vec3(node.scale.data()));
        }
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                if (!std::isfinite(m[c][r]))
                    error("{}: transform is not finite", node_label(index));
            }
        }
        return m;
    }

    std::vector<int> scene_roots() const {
        const int n_scenes = static_cast<int>(model_.scenes.size());
        const int n_nodes = static_cast<int>(model_.nodes.size());
        std::vector<int> roots;
        if (n_scenes == 0) {
            // No scene: take every node that is nobody's child.
            std::vector<char> is_child(size_t(n_nodes), 0);
            for (const tinygltf::Node& node : model_.nodes) {
                for (int c : node.children) {
                    if (c >= 0 && c < n_nodes) is_child[size_t(c)] = 1;
                }
            }
            for (int i = 0; i < n_nodes; ++i) {
                if (!is_child[size_t(i)]) roots.push_back(i);
            }
            return roots;
        }
        const int scene = model_.defaultScene < 0 ? 0 : model_.defaultScene;
        if (scene >= n_scenes) {
            error("the default scene {} does not exist (the file has {} scenes)", scene, n_scenes);
        }
        for (int n : model_.scenes[size_t(scene)].nodes) {
            if (n < 0 || n >= n_nodes) {
                error("scene {} refers to node {}, but the file has {} nodes", scene, n, n_nodes);
            }
            roots.push_back(n);
        }
        return roots;
    }

    // The scene in world space must be something a renderer in metres can light: a node scaled
    // by 0 or coordinates in the wrong units would render black without a word.
    void check_extent() const {
        const Bounds b = scene_.bounds();
        const glm::vec3 size = b.size();
        const float across = std::max({size.x, size.y, size.z});
        if (!(across >= kMinSceneExtent)) {
            error(
                "the scene is {:.3g} m across once its nodes' transforms are applied; a scene "
                "under {} m is not supported (a node scaled by 0, or coordinates not in metres?)",
                across, kMinSceneExtent);
        }
        double area = 0.0;
        for (size_t i = 0; i + 2 < scene_.indices.size(); i += 3) {
            const glm::dvec3 a(scene_.vertices[scene_.indices[i]].position);
            const glm::dvec3 e1 = glm::dvec3(scene_.vertices[scene_.indices[i + 1]].position) - a;
            const glm::dvec3 e2 = glm::dvec3(scene_.vertices[scene_.indices[i + 2]].position) - a;
            area += 0.5 * glm::length(glm::cross(e1, e2));
        }
        if (!(area > 0.0)) {
            error(
                "every triangle of the scene has zero area once its nodes' transforms are "
                "applied (all its points on a line?); a scene without area is not supported");
        }
    }

    void traverse() {
        const int n_nodes = static_cast<int>(model_.nodes.size());
        std::vector<char> visited(size_t(n_nodes), 0);
        // An explicit stack, so a deep hierarchy cannot overflow the call stack.
        std::vector<std::pair<int, glm::dmat4>> stack;
        const std::vector<int> roots = scene_roots();
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, 1.0);
        while (!stack.empty()) {
            const auto [index, parent] = stack.back();
            stack.pop_back();
            if (visited[size_t(index)]) {
                error(
                    "{} is reached more than once (a cycle in the hierarchy, or a node listed "
                    "twice or with two parents)",
                    node_label(index));
            }
            visited[size_t(index)] = 1;
            ++scene_.node_count;
            const tinygltf::Node& node = model_.nodes[size_t(index)];
            const glm::dmat4 world = parent * local_transform(index);
            if (node.mesh >= 0) emit_mesh(index, world);
            if (node.camera >= 0) add_camera(index, world);
            if (auto it = node.extensions.find(kLightsExtension); it != node.extensions.end()) {
                add_light(index, it->second, world);
            }
            for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) {
                if (*c < 0 || *c >= n_nodes) {
                    error("{} has child {}, but the file has {} nodes", node_label(index), *c,
                          n_nodes);
                }
                stack.emplace_back(*c, world);
            }
        }
    }

    void add_camera(int node_index, const glm::dmat4& world) {
        const tinygltf::Node& node = model_.nodes[size_t(node_index)];
        const int n_cameras = static_cast<int>(model_.cameras.size());
        if (node.camera >= n_cameras) {
            error("{} refers to camera {}, but the file has {} cameras", node_label(node_index),
                  node.camera, n_cameras);
        }
        const tinygltf::Camera& c = model_.cameras[size_t(node.camera)];
        const std::string name = !c.name.empty()      ? c.name
                                 : !node.name.empty() ? node.name
                                                      : fmt::format("camera {}", node.camera);
        const std::string where = fmt::format("camera {} ('{}')", node.camera, name);
        if (c.type != "perspective") {
            warn("{}: type '{}' is not supported (only perspective cameras); skipped", where,
                 c.type);
            return;
        }
        const tinygltf::PerspectiveCamera& p = c.perspective;
        if (!(p.yfov > 0.0) || !(p.yfov < glm::pi<double>())) {
            error("{}: yfov {} is not in (0, pi)", where, p.yfov);
        }
        if (!(p.znear > 0.0) || !std::isfinite(p.znear)) {
            error("{}: znear {} is not positive", where, p.znear);
        }
        if (!(p.aspectRatio >= 0.0) || !std::isfinite(p.aspectRatio)) {
            error("{}: aspectRatio {} is invalid", where, p.aspectRatio);
        }
        if (!std::isfinite(p.zfar) || (p.zfar != 0.0 && p.zfar <= p.znear)) {
            error("{}: zfar {} is not beyond znear {}", where, p.zfar, p.znear);
        }
        Camera out;
        out.name = name;
        const glm::dvec3 forward = glm::dvec3(world * glm::dvec4(0.0, 0.0, -1.0, 0.0));
        glm::dvec3 up = glm::dvec3(world * glm::dvec4(0.0, 1.0, 0.0, 0.0));
        if (!(glm::length(forward) > 1e-12)) {
            error("{}: {}'s transform is degenerate", where, node_label(node_index));
        }
        const glm::dvec3 f = glm::normalize(forward);
        up -= f * glm::dot(up, f);
        if (!(glm::length(up) > 1e-12)) {
            error("{}: {}'s transform is degenerate", where, node_label(node_index));
        }
        const glm::dvec3 position = glm::dvec3(world * glm::dvec4(0.0, 0.0, 0.0, 1.0));
        if (glm::any(glm::greaterThan(glm::abs(position), glm::dvec3(options_.max_coordinate)))) {
            error("{}: {} places the camera at ({}, {}, {}), beyond {} m from the origin", where,
                  node_label(node_index), position.x, position.y, position.z,
                  options_.max_coordinate);
        }
        out.position = glm::vec3(position);
        out.forward = glm::vec3(f);
        out.up = glm::vec3(glm::normalize(up));
        out.vertical_fov = static_cast<float>(p.yfov);
        out.aspect = static_cast<float>(p.aspectRatio);
        // zfar 0 asks for an infinite projection; Camera has no such mode, so pick a far plane
        // far enough for any scene at the exporter's near plane. No scene reaches past a few
        // times max_coordinate, and a float depth buffer resolves at most kMaxDepthRatio: a
        // wider range moves the near plane out, with a warning, rather than rendering garbage.
        double znear = p.znear;
        double zfar = p.zfar > 0.0 ? p.zfar : std::max(double(out.zfar), znear * 1.0e5);
        const double reach = 4.0 * double(options_.max_coordinate);
        if (zfar > reach) {
            warn("{}: zfar {} is beyond any scene; using {}", where, zfar, reach);
            zfar = reach;
        }
        if (zfar / znear > kMaxDepthRatio) {
            warn(
                "{}: zfar / znear = {:.3g} is more than the depth buffer resolves ({:.0g}); "
                "znear {} raised to {}",
                where, zfar / znear, kMaxDepthRatio, znear, zfar / kMaxDepthRatio);
            znear = zfar / kMaxDepthRatio;
        }
        out.znear = static_cast<float>(znear);
        out.zfar = static_cast<float>(zfar);
        scene_.cameras.push_back(std::move(out));
    }

    void add_light(int node_index, const tinygltf::Value& ext, const glm::dmat4& world) {
        if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsNumber()) {
            error("{}: the {} extension has no 'light' index", node_label(node_index),
                  kLightsExtension);
        }
        const int index = ext.Get("light").GetNumberAsInt();
        const int n_lights = static_cast<int>(model_.lights.size());
        if (index < 0 || index >= n_lights) {
            error("{} refers to light {}, but the file defines {} lights", node_label(node_index),
                  index, n_lights);
        }
        const tinygltf::Light& l = model_.lights[size_t(index)];
        const std::string name = !l.name.empty() ? l.name
                                 : !model_.nodes[size_t(node_index)].name.empty()
                                     ? model_.nodes[size_t(node_index)].name
                                     : fmt::format("light {}", index);
        const std::string where = fmt::format("light {} ('{}')", index, name);
        if (l.type != "directional") {
            warn("{}: {} lights are not supported (only directional); skipped", where, l.type);
            return;
        }
        glm::vec3 color = factor3(l.color, glm::vec3(1.0f), where, "color");
        if (glm::any(glm::lessThan(color, glm::vec3(0.0f)))) {
            error("{}: color has a negative component", where);
        }
        if (!(l.intensity >= 0.0) || !std::isfinite(l.intensity)) {
            error("{}: intensity {} is not a finite non-negative number", where, l.intensity);
        }
        const glm::dvec3 travel = glm::dvec3(world * glm::dvec4(0.0, 0.0, -1.0, 0.0));
        if (!(glm::length(travel) > 1e-12)) {
            error("{}: {}'s transform is degenerate", where, node_label(node_index));
        }
        DirectionalLight out;
        out.name = name;
        out.direction = glm::vec3(glm::normalize(travel));
        // Keep the colour's largest component at 1 (Scene's convention) and move the rest into
        // the irradiance; in double, so that an absurd intensity is caught before it overflows.
        const float peak = std::max({color.r, color.g, color.b});
        double irradiance = l.intensity / kLuxPerWatt;
        if (peak > 1.0f) {
            color /= peak;
            irradiance *= peak;
        }
        if (irradiance > double(kMaxIrradiance)) {
            error(
                "{}: intensity {} lux (with its colour {} W/m^2) is more than the {} W/m^2 a "
                "light may have: brighter lights are not supported (100 suns; the HDR targets "
                "are 16-bit floats); scale the light down",
                where, l.intensity, irradiance, kMaxIrradiance);
        }
        out.irradiance = static_cast<float>(irradiance);
        out.color = color;
        scene_.lights.push_back(std::move(out));
    }

    // --- geometry ----------------------------------------------------------------------------

    void emit_mesh(int node_index, const glm::dmat4& world) {
        const tinygltf::Node& node = model_.nodes[size_t(node_index)];
        const int n_meshes = static_cast<int>(model_.meshes.size());
        if (node.mesh >= n_meshes) {
            error("{} refers to mesh {}, but the file has {} meshes", node_label(node_index),
                  node.mesh, n_meshes);
        }
        const glm::dmat3 linear(world);
        const glm::dmat3 normals = normal_matrix(linear);
        const bool mirrored = glm::determinant(linear) < 0.0;
        const tinygltf::Mesh& mesh = model_.meshes[size_t(node.mesh)];
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            emit_primitive(node.mesh, static_cast<int>(p), world, normals, mirrored);
        }
    }

    std::vector<uint32_t> triangles(const tinygltf::Primitive& prim, const std::string& where,
                                    size_t vertex_count) const {
        std::vector<uint32_t> indices;
        if (prim.indices >= 0) {
            const AccessorView v = accessor(
                prim.indices, where + " indices", TINYGLTF_TYPE_SCALAR,
                {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
            indices.resize(v.count);
            for (size_t i = 0; i < v.count; ++i) {
                indices[i] = v.index_value(i);
                if (indices[i] >= vertex_count) {
                    error(
                        "{}: index {} at position {} (accessor {}) is out of range: the "
                        "primitive has {} vertices",
                        where, indices[i], i, v.index, vertex_count);
                }
            }
        } else {
            indices.resize(vertex_count);
            for (size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<uint32_t>(i);
        }

        const auto degenerate = [](uint32_t a, uint32_t b, uint32_t c) {
            return a == b || b == c || a == c;
        };
        std::vector<uint32_t> out;
        switch (prim.mode) {
            case TINYGLTF_MODE_TRIANGLES:
                if (indices.size() % 3 != 0) {
                    error(
                        "{}: {} {} is not a multiple of 3 (mode TRIANGLES): a partial triangle "
                        "at the end is not supported",
                        where, indices.size(), prim.indices >= 0 ? "indices" : "vertices");
                }
                return indices;
            case TINYGLTF_MODE_TRIANGLE_STRIP:
                for (size_t i = 0; i + 2 < indices.size(); ++i) {
                    // Every other strip triangle is reversed to keep the winding.
                    const uint32_t a = indices[i];
                    const uint32_t b = indices[i + 1 + (i % 2)];
                    const uint32_t c = indices[i + 2 - (i % 2)];
                    if (!degenerate(a, b, c)) out.insert(out.end(), {a, b, c});
                }
                return out;
            case TINYGLTF_MODE_TRIANGLE_FAN:
                for (size_t i = 1; i + 1 < indices.size(); ++i) {
                    const uint32_t a = indices[i];
                    const uint32_t b = indices[i + 1];
                    const uint32_t c = indices[0];
                    if (!degenerate(a, b, c)) out.insert(out.end(), {a, b, c});
                }
                return out;
            default:
                error("{}: mode {} is not a triangle mode", where, prim.mode);
        }
    }

    void emit_primitive(int mesh_index, int prim_index, const glm::dmat4& world,
                        const glm::dmat3& normal_mat, bool mirrored) {
        const tinygltf::Primitive& prim =
            model_.meshes[size_t(mesh_index)].primitives[size_t(prim_index)];
        const std::string where = fmt::format("mesh '{}' ({}) primitive {}", mesh_name(mesh_index),
                                              mesh_index, prim_index);
        if (prim.mode == TINYGLTF_MODE_POINTS || prim.mode == TINYGLTF_MODE_LINE ||
            prim.mode == TINYGLTF_MODE_LINE_LOOP || prim.mode == TINYGLTF_MODE_LINE_STRIP) {
            warn("{}: mode {} (points or lines) is not supported; skipped", where, prim.mode);
            return;
        }
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            error("{}: mode {} is not a valid primitive mode", where, prim.mode);
        }
        const auto attribute = [&](const char* name) -> int {
            auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        const int position_index = attribute("POSITION");
        if (position_index < 0) error("{} has no POSITION attribute", where);
        const AccessorView positions =
            accessor(position_index, where + " POSITION", TINYGLTF_TYPE_VEC3,
                     {TINYGLTF_COMPONENT_TYPE_FLOAT});
        const size_t n = positions.count;
        if (scene_.vertices.size() + n > std::numeric_limits<uint32_t>::max()) {
            error("{}: the scene exceeds 2^32 vertices", where);
        }

        uint32_t material = 0;
        if (prim.material < 0) {
            material = default_material();
        } else if (size_t(prim.material) >= model_.materials.size()) {
            error("{} refers to material {}, but the file has {} materials", where, prim.material,
                  model_.materials.size());
        } else {
            material = static_cast<uint32_t>(prim.material);
        }

        std::vector<uint32_t> tris = triangles(prim, where, n);
        if (mirrored) {
            for (size_t t = 0; t + 2 < tris.size(); t += 3) std::swap(tris[t + 1], tris[t + 2]);
        }

        std::vector<Vertex> verts(n);
        for (size_t i = 0; i < n; ++i) {
            verts[i].normal = glm::vec3(0.0f);  // zero: to be computed
            const glm::dvec3 local(positions.component(i, 0), positions.component(i, 1),
                                   positions.component(i, 2));
            if (!finite(local)) {
                error(
                    "{}: POSITION (accessor {}) element {} is not finite (NaN or Inf): ({}, {}, "
                    "{})",
                    where, positions.index, i, local.x, local.y, local.z);
            }
            const glm::dvec3 p = glm::dvec3(world * glm::dvec4(local, 1.0));
            const double max_coordinate = options_.max_coordinate;
            if (!finite(p) || glm::any(glm::greaterThan(glm::abs(p), glm::dvec3(max_coordinate)))) {
                error(
                    "{}: POSITION element {} lies at ({}, {}, {}) after the node transforms, "
                    "beyond the {} m from the origin a vertex may be (LoadOptions::"
                    "max_coordinate)",
                    where, i, p.x, p.y, p.z, max_coordinate);
            }
            verts[i].position = glm::vec3(p);
        }

        bool need_normals = true;
        if (const int normal_index = attribute("NORMAL"); normal_index >= 0) {
            const AccessorView v = accessor(normal_index, where + " NORMAL", TINYGLTF_TYPE_VEC3,
                                            {TINYGLTF_COMPONENT_TYPE_FLOAT});
            if (v.count != n) {
                error("{}: NORMAL (accessor {}) has {} elements but POSITION has {}", where,
                      v.index, v.count, n);
            }
            need_normals = false;
            for (size_t i = 0; i < n; ++i) {
                const glm::dvec3 local(v.component(i, 0), v.component(i, 1), v.component(i, 2));
                if (!finite(local)) {
                    error("{}: NORMAL (accessor {}) element {} is not finite", where, v.index, i);
                }
                const glm::dvec3 w = normal_mat * local;
                const double len = glm::length(w);
                if (len > 1e-20 && std::isfinite(len)) {
                    verts[i].normal = glm::vec3(w / len);
                } else {
                    need_normals = true;  // left at zero, computed below
                }
            }
        }
        if (need_normals) compute_normals(verts, tris);

        const int uv_index = attribute("TEXCOORD_0");
        const bool textured =
            prim.material >= 0 &&
            model_.materials[size_t(prim.material)].pbrMetallicRoughness.baseColorTexture.index >=
                0;
        if (uv_index < 0 && textured) {
            warn(
                "{}: no TEXCOORD_0 for its material's baseColorTexture; the texture is sampled at "
                "(0, 0)",
                where);
        }
        if (uv_index >= 0) {
            const AccessorView v =
                accessor(uv_index, where + " TEXCOORD_0", TINYGLTF_TYPE_VEC2,
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            if (v.count != n) {
                error("{}: TEXCOORD_0 (accessor {}) has {} elements but POSITION has {}", where,
                      v.index, v.count, n);
            }
            for (size_t i = 0; i < n; ++i) {
                const glm::vec2 uv(v.component(i, 0), v.component(i, 1));
                if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
                    error("{}: TEXCOORD_0 (accessor {}) element {} is not finite", where, v.index,
                          i);
                }
                verts[i].uv = uv;
            }
        }

        if (tris.empty()) {
            warn("{}: no triangles; skipped", where);
            return;
        }
        if (scene_.indices.size() + tris.size() > std::numeric_limits<uint32_t>::max()) {
            error("{}: the scene exceeds 2^32 indices", where);
        }
        const auto base = static_cast<uint32_t>(scene_.vertices.size());
        Draw draw;
        draw.first_index = static_cast<uint32_t>(scene_.indices.size());
        draw.index_count = static_cast<uint32_t>(tris.size());
        draw.material = material;
        draw.mesh = static_cast<uint32_t>(mesh_index);
        scene_.vertices.insert(scene_.vertices.end(), verts.begin(), verts.end());
        for (uint32_t i : tris) scene_.indices.push_back(base + i);
        scene_.draws.push_back(draw);
    }

    // Smooth area-weighted normals (the unnormalised face cross products summed per vertex) for
    // the vertices whose normal is missing (zero), from the world-space, final-winding
    // triangles, so they point to the front side.
    static void compute_normals(std::vector<Vertex>& verts, const std::vector<uint32_t>& tris) {
        std::vector<glm::dvec3> sums(verts.size(), glm::dvec3(0.0));
        for (size_t t = 0; t + 2 < tris.size(); t += 3) {
            const glm::dvec3 a(verts[tris[t]].position);
            const glm::dvec3 b(verts[tris[t + 1]].position);
            const glm::dvec3 c(verts[tris[t + 2]].position);
            const glm::dvec3 face = glm::cross(b - a, c - a);
            for (int k = 0; k < 3; ++k) sums[tris[t + size_t(k)]] += face;
        }
        for (size_t i = 0; i < verts.size(); ++i) {
            if (verts[i].normal != glm::vec3(0.0f)) continue;
            const double len = glm::length(sums[i]);
            verts[i].normal = len > 0.0 && std::isfinite(len) ? glm::vec3(sums[i] / len)
                                                              : glm::vec3(0.0f, 1.0f, 0.0f);
        }
    }

    fs::path path_;
    LoadOptions options_;
    uint64_t budget_ = 0;  // bytes left to read
    std::span<const uint8_t> contents_;
    bool in_memory_ = false;
    // Indices past their arrays; where the loader uses one it fails, the rest become warnings.
    std::vector<std::string> dangling_;
    tinygltf::Model model_;
    Scene scene_;
    std::map<int, int32_t> image_textures_;
    std::optional<uint32_t> default_material_;
};

}  // namespace

Scene load_gltf(const std::filesystem::path& path, const LoadOptions& options) {
    return Loader(path, options).load();
}

Scene load_gltf(std::span<const uint8_t> contents, const std::filesystem::path& path,
                const LoadOptions& options) {
    return Loader(path, options, contents, true).load();
}

}  // namespace eng::scene
