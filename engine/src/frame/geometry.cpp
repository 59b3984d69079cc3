#include "engine/frame/geometry.hpp"

#include <cmath>

#include "engine/util/error.hpp"

namespace eng::frame {

void check_mesh_draw(const MeshDraw& d, const char* pass) {
    const MeshBuffers& m = d.mesh;
    const char* fix = "(see engine/frame/geometry.hpp for the mesh contract)";
    if (m.vertex_buffer == VK_NULL_HANDLE)
        fail("{}: a mesh draw has no vertex buffer {}", pass, fix);
    if (m.index_buffer == VK_NULL_HANDLE) fail("{}: a mesh draw has no index buffer {}", pass, fix);
    if (m.stride < 12) {
        fail("{}: a mesh draw's vertex stride is {} bytes; a position alone takes 12 {}", pass,
             m.stride, fix);
    }
    const auto fits = [&](uint32_t offset, uint32_t size) { return offset + size <= m.stride; };
    if (!fits(m.position_offset, 12) || !fits(m.normal_offset, 12) ||
        (m.uv_offset && !fits(*m.uv_offset, 8))) {
        fail(
            "{}: a mesh draw's attribute offsets (position {}, normal {}, uv {}) do not fit its "
            "{}-byte stride {}",
            pass, m.position_offset, m.normal_offset, m.uv_offset ? int64_t(*m.uv_offset) : -1,
            m.stride, fix);
    }
    if (m.index_type != VK_INDEX_TYPE_UINT32 && m.index_type != VK_INDEX_TYPE_UINT16) {
        fail("{}: a mesh draw's index type is {}; use VK_INDEX_TYPE_UINT16 or UINT32", pass,
             int(m.index_type));
    }
    if (m.index_count % 3 != 0) {
        fail("{}: a mesh draw has {} indices, not a whole number of triangles {}", pass,
             m.index_count, fix);
    }
    if (d.base_color_texture != VK_NULL_HANDLE && (!m.uv_offset || d.sampler == VK_NULL_HANDLE)) {
        fail(
            "{}: a mesh draw has a base colour texture but no {}; give both uv_offset and a "
            "sampler, or no texture",
            pass, m.uv_offset ? "sampler" : "uvs");
    }
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            if (!std::isfinite(d.model[i][j]))
                fail("{}: a mesh draw's model matrix is not finite", pass);
        }
    }
}

}  // namespace eng::frame
