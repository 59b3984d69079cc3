#pragma once
// Helpers for the scene tests: geometry invariants every loaded or built scene must satisfy, a
// small glTF writer for hand-made test files, and a ray cast for shadow checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/scene/scene.hpp"
#include "engine/util/error.hpp"
#include "gpu_fixture.hpp"

// Message checks that print the whole message when they fail.
#define EXPECT_CONTAINS(text, fragment)                            \
    EXPECT_NE(std::string(text).find(fragment), std::string::npos) \
        << "expected \"" << (fragment) << "\" in: " << (text)
#define EXPECT_STARTS_WITH(text, prefix)               \
    EXPECT_TRUE(std::string(text).starts_with(prefix)) \
        << "expected \"" << (prefix) << "\" at the start of: " << (text)

namespace eng::test {

// A folder of its own per test under the build's test output.
inline std::filesystem::path temp_dir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    const std::filesystem::path dir = output_dir() / info->name();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// Indices in range, draws covering valid ranges, unit normals, finite positions and, where
// `check_winding`, every triangle's geometric normal agreeing with its vertex normals (CCW front
// faces).
inline void expect_valid_geometry(const scene::Scene& s, bool check_winding) {
    ASSERT_EQ(s.indices.size() % 3, 0u);
    for (uint32_t i : s.indices) ASSERT_LT(i, s.vertices.size());
    for (const auto& d : s.draws) {
        EXPECT_EQ(d.index_count % 3, 0u);
        EXPECT_LE(uint64_t(d.first_index) + d.index_count, s.indices.size());
        EXPECT_LT(d.material, s.materials.size());
        EXPECT_LT(d.mesh, s.meshes.size());
    }
    size_t bad_normals = 0, bad_winding = 0, checked = 0;
    for (const auto& v : s.vertices) {
        EXPECT_TRUE(std::isfinite(v.position.x) && std::isfinite(v.position.y) &&
                    std::isfinite(v.position.z));
        // "Not within", so that a NaN normal counts.
        if (!(std::abs(glm::length(v.normal) - 1.0f) <= 1e-4f)) ++bad_normals;
    }
    EXPECT_EQ(bad_normals, 0u) << "vertices with non-unit normals";
    if (!check_winding) return;
    for (size_t t = 0; t < s.indices.size(); t += 3) {
        const auto& a = s.vertices[s.indices[t]];
        const auto& b = s.vertices[s.indices[t + 1]];
        const auto& c = s.vertices[s.indices[t + 2]];
        const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
        const float len = glm::length(face);
        if (len < 1e-10f) continue;
        ++checked;
        const glm::vec3 n = face / len;
        if (glm::dot(n, a.normal) <= 0.2f || glm::dot(n, b.normal) <= 0.2f ||
            glm::dot(n, c.normal) <= 0.2f) {
            if (bad_winding++ < 5) {
                ADD_FAILURE() << "triangle " << t / 3 << " winds against its normals: face (" << n.x
                              << ", " << n.y << ", " << n.z << "), vertex normal (" << a.normal.x
                              << ", " << a.normal.y << ", " << a.normal.z << ")";
            }
        }
    }
    EXPECT_EQ(bad_winding, 0u);
    EXPECT_GT(checked, 0u);
}

// Möller-Trumbore; true when the ray from `origin` along `dir` hits any triangle of `s` at a
// distance in (t_min, t_max).
inline bool ray_hits(const scene::Scene& s, glm::vec3 origin, glm::vec3 dir, float t_min,
                     float t_max) {
    for (size_t t = 0; t < s.indices.size(); t += 3) {
        const glm::vec3 a = s.vertices[s.indices[t]].position;
        const glm::vec3 e1 = s.vertices[s.indices[t + 1]].position - a;
        const glm::vec3 e2 = s.vertices[s.indices[t + 2]].position - a;
        const glm::vec3 p = glm::cross(dir, e2);
        const float det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12f) continue;
        const float inv = 1.0f / det;
        const glm::vec3 o = origin - a;
        const float u = glm::dot(o, p) * inv;
        if (u < 0.0f || u > 1.0f) continue;
        const glm::vec3 q = glm::cross(o, e1);
        const float v = glm::dot(dir, q) * inv;
        if (v < 0.0f || u + v > 1.0f) continue;
        const float hit = glm::dot(e2, q) * inv;
        if (hit > t_min && hit < t_max) return true;
    }
    return false;
}

inline void write_bytes(const std::filesystem::path& path, const void* data, size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    ASSERT_TRUE(out.good()) << path;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
    write_bytes(path, text.data(), text.size());
}

// Builds the buffers, bufferViews and accessors of a test glTF; the test supplies the rest of
// the JSON (meshes, nodes, scenes, ...).
class GltfWriter {
public:
    std::vector<uint8_t> bin;

    int view(const void* data, size_t bytes, int stride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        const size_t offset = bin.size();
        bin.resize(offset + bytes);
        std::memcpy(bin.data() + offset, data, bytes);
        views_.push_back(fmt::format(R"({{"buffer":0,"byteOffset":{},"byteLength":{}{}}})", offset,
                                     bytes,
                                     stride ? fmt::format(R"(,"byteStride":{})", stride) : ""));
        return int(views_.size() - 1);
    }

    // `bounds` (e.g. R"(,"min":[0,0,0],"max":[1,1,1])") is appended to the accessor.
    int accessor(int view, int component_type, size_t count, const char* type,
                 size_t byte_offset = 0, const std::string& bounds = "") {
        accessors_.push_back(fmt::format(
            R"({{"bufferView":{},"byteOffset":{},"componentType":{},"count":{},"type":"{}"{}}})",
            view, byte_offset, component_type, count, type, bounds));
        return int(accessors_.size() - 1);
    }

    // With min and max, which glTF requires of POSITION (of the finite values: a test may
    // store NaN on purpose, and JSON has no NaN).
    int vec3(const std::vector<glm::vec3>& v) {
        glm::vec3 lo(0.0f), hi(0.0f);
        bool any = false;
        for (const glm::vec3& p : v) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
            lo = any ? glm::min(lo, p) : p;
            hi = any ? glm::max(hi, p) : p;
            any = true;
        }
        const std::string bounds = fmt::format(R"(,"min":[{},{},{}],"max":[{},{},{}])", lo.x, lo.y,
                                               lo.z, hi.x, hi.y, hi.z);
        return accessor(view(v.data(), v.size() * sizeof(glm::vec3)), 5126, v.size(), "VEC3", 0,
                        bounds);
    }
    int indices16(const std::vector<uint16_t>& i) {
        return accessor(view(i.data(), i.size() * 2), 5123, i.size(), "SCALAR");
    }
    int indices32(const std::vector<uint32_t>& i) {
        return accessor(view(i.data(), i.size() * 4), 5125, i.size(), "SCALAR");
    }

    // The JSON document; `rest` is inserted after the accessors (starts with a comma).
    // `byte_length` overrides the buffer's declared length; `uri` empty means the GLB's BIN
    // chunk.
    std::string json(const std::string& rest, const std::string& uri,
                     size_t byte_length = SIZE_MAX) const {
        std::string views, accessors;
        for (size_t i = 0; i < views_.size(); ++i) views += (i ? "," : "") + views_[i];
        for (size_t i = 0; i < accessors_.size(); ++i) {
            accessors += (i ? "," : "") + accessors_[i];
        }
        const size_t length = byte_length == SIZE_MAX ? bin.size() : byte_length;
        const std::string buffer =
            uri.empty() ? fmt::format(R"({{"byteLength":{}}})", length)
                        : fmt::format(R"({{"byteLength":{},"uri":"{}"}})", length, uri);
        return fmt::format(
            R"({{"asset":{{"version":"2.0"}},"buffers":[{}],"bufferViews":[{}],"accessors":[{}]{}}})",
            buffer, views, accessors, rest);
    }

    // `name`.gltf beside `name`.bin in `dir`; returns the .gltf path.
    std::filesystem::path write(const std::filesystem::path& dir, const std::string& name,
                                const std::string& rest) const {
        write_bytes(dir / (name + ".bin"), bin.data(), bin.size());
        write_text(dir / (name + ".gltf"), json(rest, name + ".bin"));
        return dir / (name + ".gltf");
    }

    std::vector<uint8_t> glb(const std::string& rest) const {
        std::string text = json(rest, "");
        while (text.size() % 4) text.push_back(' ');
        std::vector<uint8_t> data = bin;
        while (data.size() % 4) data.push_back(0);
        std::vector<uint8_t> out;
        auto u32 = [&](uint32_t v) {
            for (int k = 0; k < 4; ++k) out.push_back(uint8_t(v >> (8 * k)));
        };
        u32(0x46546C67u);
        u32(2);
        u32(uint32_t(12 + 8 + text.size() + 8 + data.size()));
        u32(uint32_t(text.size()));
        u32(0x4E4F534Au);
        out.insert(out.end(), text.begin(), text.end());
        u32(uint32_t(data.size()));
        u32(0x004E4942u);
        out.insert(out.end(), data.begin(), data.end());
        return out;
    }

private:
    std::vector<std::string> views_, accessors_;
};

// The eng::Error message `fn` throws, or a failure when it throws nothing.
template <typename Fn>
std::string error_of(Fn&& fn) {
    try {
        fn();
    } catch (const eng::Error& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "threw a non-eng::Error: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "expected an eng::Error";
    return {};
}

}  // namespace eng::test
