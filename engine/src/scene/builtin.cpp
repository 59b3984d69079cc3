#include "engine/scene/builtin.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <utility>

#include <glm/gtc/constants.hpp>

#include "engine/util/error.hpp"

namespace eng::scene {
namespace {

constexpr float kPi = glm::pi<float>();

enum Face : uint32_t {
    kNegX = 1u << 0,
    kPosX = 1u << 1,
    kNegY = 1u << 2,
    kPosY = 1u << 3,
    kNegZ = 1u << 4,
    kPosZ = 1u << 5,
    kAllFaces = 63u,
};

// Newell's normal: robust for slightly non-planar quads such as the Cornell box's red wall.
glm::vec3 newell_normal(std::span<const glm::vec3> p) {
    glm::vec3 n(0.0f);
    for (size_t i = 0; i < p.size(); ++i) {
        const glm::vec3& a = p[i];
        const glm::vec3& b = p[(i + 1) % p.size()];
        n += glm::vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x),
                       (a.x - b.x) * (a.y + b.y));
    }
    return n;
}

// Planar texture coordinates in metres, projected along the normal's dominant axis.
glm::vec2 planar_uv(const glm::vec3& p, const glm::vec3& n) {
    const glm::vec3 a = glm::abs(n);
    if (a.x >= a.y && a.x >= a.z) return {p.z, p.y};
    if (a.y >= a.z) return {p.x, p.z};
    return {p.x, p.y};
}

// Appends geometry to a Scene mesh by mesh; within a mesh, one Draw per material in the order
// the materials were first used.
class Builder {
public:
    explicit Builder(Scene& scene) : scene_(scene) {}

    // Roughness 1 is Lambert (no specular lobe) in this engine.
    uint32_t material(std::string name, glm::vec3 albedo, float roughness = 1.0f) {
        Material m;
        m.name = std::move(name);
        m.base_color = glm::vec4(albedo, 1.0f);
        m.metallic = 0.0f;
        m.roughness = roughness;
        scene_.materials.push_back(std::move(m));
        return static_cast<uint32_t>(scene_.materials.size() - 1);
    }

    void mesh(std::string name) {
        flush();
        mesh_name_ = std::move(name);
        open_ = true;
    }

    void use(uint32_t material) { material_ = material; }

    // A convex planar polygon, fanned from its first corner, wound counter-clockwise seen from
    // `outward` (the corners may come in either order).
    void polygon(std::vector<glm::vec3> corners, glm::vec3 outward) {
        glm::vec3 n = newell_normal(corners);
        if (glm::dot(n, outward) < 0.0f) {
            // Reversing all but the first corner keeps the same fan diagonals.
            std::reverse(corners.begin() + 1, corners.end());
            n = -n;
        }
        n = glm::normalize(n);
        const auto base = static_cast<uint32_t>(scene_.vertices.size());
        for (const glm::vec3& p : corners) scene_.vertices.push_back({p, n, planar_uv(p, n)});
        auto& out = indices();
        for (uint32_t i = 1; i + 1 < corners.size(); ++i)
            out.insert(out.end(), {base, base + i, base + i + 1});
    }

    void quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 outward) {
        polygon({a, b, c, d}, outward);
    }

    // An axis-aligned box's faces selected by `faces` (Face bits), normals outward.
    void box(glm::vec3 lo, glm::vec3 hi, uint32_t faces = kAllFaces) {
        if (faces & kNegX) {
            quad({lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {lo.x, hi.y, lo.z},
                 {-1, 0, 0});
        }
        if (faces & kPosX) {
            quad({hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z},
                 {1, 0, 0});
        }
        if (faces & kNegY) {
            quad({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z},
                 {0, -1, 0});
        }
        if (faces & kPosY) {
            quad({lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z},
                 {0, 1, 0});
        }
        if (faces & kNegZ) {
            quad({lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, lo.y, lo.z},
                 {0, 0, -1});
        }
        if (faces & kPosZ) {
            quad({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z},
                 {0, 0, 1});
        }
    }

    // The curved side of a vertical `sides`-sided prism (a column shaft) with smooth radial
    // normals; the caps are left out because plinths and capitals cover them.
    void column(glm::vec2 center_xz, float radius, int sides, float y0, float y1) {
        for (int k = 0; k < sides; ++k) {
            const float t0 = 2.0f * kPi * float(k) / float(sides);
            const float t1 = 2.0f * kPi * float(k + 1) / float(sides);
            const glm::vec3 n0(std::cos(t0), 0.0f, std::sin(t0));
            const glm::vec3 n1(std::cos(t1), 0.0f, std::sin(t1));
            const glm::vec3 c0(center_xz.x, 0.0f, center_xz.y);
            const glm::vec3 p0 = c0 + radius * n0, p1 = c0 + radius * n1;
            // (bottom 0, top 0, top 1) is counter-clockwise seen from outside for angles
            // increasing from +X towards +Z.
            const auto base = static_cast<uint32_t>(scene_.vertices.size());
            const float arc0 = radius * t0, arc1 = radius * t1;
            scene_.vertices.push_back({{p0.x, y0, p0.z}, n0, {arc0, y0}});
            scene_.vertices.push_back({{p0.x, y1, p0.z}, n0, {arc0, y1}});
            scene_.vertices.push_back({{p1.x, y1, p1.z}, n1, {arc1, y1}});
            scene_.vertices.push_back({{p1.x, y0, p1.z}, n1, {arc1, y0}});
            auto& out = indices();
            out.insert(out.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    }

    // A smooth sheet through a grid of points (rows x columns), wound counter-clockwise seen
    // from `outward`, with area-weighted vertex normals.
    void sheet(const std::vector<std::vector<glm::vec3>>& grid, glm::vec3 outward) {
        const size_t rows = grid.size(), cols = grid[0].size();
        const auto base = static_cast<uint32_t>(scene_.vertices.size());
        auto at = [&](size_t r, size_t c) { return base + static_cast<uint32_t>(r * cols + c); };
        const glm::vec3 first = glm::cross(grid[1][0] - grid[0][0], grid[0][1] - grid[0][0]);
        const bool flip = glm::dot(first, outward) < 0.0f;
        std::vector<uint32_t> tris;
        for (size_t r = 0; r + 1 < rows; ++r) {
            for (size_t c = 0; c + 1 < cols; ++c) {
                // (r,c) -> (r+1,c) -> (r,c+1) is the orientation `first` measured.
                std::array<uint32_t, 6> t{at(r, c), at(r + 1, c),     at(r + 1, c + 1),
                                          at(r, c), at(r + 1, c + 1), at(r, c + 1)};
                if (flip) {
                    std::swap(t[1], t[2]);
                    std::swap(t[4], t[5]);
                }
                tris.insert(tris.end(), t.begin(), t.end());
            }
        }
        std::vector<glm::vec3> normals(rows * cols, glm::vec3(0.0f));
        auto position = [&](uint32_t i) { return grid[(i - base) / cols][(i - base) % cols]; };
        for (size_t t = 0; t < tris.size(); t += 3) {
            const glm::vec3 a = position(tris[t]), b = position(tris[t + 1]),
                            c = position(tris[t + 2]);
            const glm::vec3 face = glm::cross(b - a, c - a);
            for (int k = 0; k < 3; ++k) normals[tris[t + size_t(k)] - base] += face;
        }
        for (size_t r = 0; r < rows; ++r) {
            for (size_t c = 0; c < cols; ++c) {
                const glm::vec2 uv(float(c) / float(cols - 1), float(r) / float(rows - 1));
                scene_.vertices.push_back({grid[r][c], glm::normalize(normals[r * cols + c]), uv});
            }
        }
        auto& out = indices();
        out.insert(out.end(), tris.begin(), tris.end());
    }

    void finish() {
        flush();
        scene_.node_count = static_cast<uint32_t>(scene_.meshes.size() + scene_.lights.size() +
                                                  scene_.cameras.size());
    }

private:
    std::vector<uint32_t>& indices() {
        if (!open_) fail("builtin scene: geometry added before a mesh was started");
        for (auto& [material, list] : pending_) {
            if (material == material_) return list;
        }
        pending_.emplace_back(material_, std::vector<uint32_t>{});
        return pending_.back().second;
    }

    void flush() {
        if (!open_) return;
        MeshInfo info;
        info.name = mesh_name_;
        const auto mesh_index = static_cast<uint32_t>(scene_.meshes.size());
        for (auto& [material, list] : pending_) {
            if (list.empty()) continue;
            Draw d;
            d.first_index = static_cast<uint32_t>(scene_.indices.size());
            d.index_count = static_cast<uint32_t>(list.size());
            d.material = material;
            d.mesh = mesh_index;
            scene_.indices.insert(scene_.indices.end(), list.begin(), list.end());
            scene_.draws.push_back(d);
            ++info.primitives;
        }
        scene_.meshes.push_back(std::move(info));
        pending_.clear();
        open_ = false;
    }

    Scene& scene_;
    std::string mesh_name_;
    bool open_ = false;
    uint32_t material_ = 0;
    std::vector<std::pair<uint32_t, std::vector<uint32_t>>> pending_;
};

// ---- Cornell box ----------------------------------------------------------------------------

// Published Cornell box coordinates (mm; x across, y up, z into the box) to glTF metres, the
// conversion scene_info.json documents: X = (278 - x) / 1000, Y = y / 1000, Z = -z / 1000.
// It is a half-turn about Y, so the published counter-clockwise order survives.
glm::vec3 cornell(float x, float y, float z) {
    return {(278.0f - x) / 1000.0f, y / 1000.0f, -z / 1000.0f};
}

// The published light's centre, where the 250 mm ceiling hole is centred.
constexpr float kLightCenterX = 278.0f;  // (213 + 343) / 2
constexpr float kLightCenterZ = 279.5f;  // (227 + 332) / 2
constexpr float kHoleHalf = 125.0f;
constexpr float kShell = 5.0f;  // exterior shell offset, mm

// A horizontal ring (outer quad minus the centred square hole) as four trapezoids, each
// (outer k, outer k+1, inner k+1, inner k), the way the Blender scene triangulates it.
void ceiling_with_hole(Builder& b, const std::array<glm::vec3, 4>& outer,
                       const std::array<glm::vec3, 4>& inner, glm::vec3 outward) {
    for (size_t k = 0; k < 4; ++k) {
        const size_t n = (k + 1) % 4;
        b.quad(outer[k], outer[n], inner[n], inner[k], outward);
    }
}

// The hole's corners in the same quadrants as the ceiling corners (556,0), (556,559.2),
// (0,559.2), (0,0).
std::array<glm::vec3, 4> hole_corners(float y) {
    const float x0 = kLightCenterX + kHoleHalf, x1 = kLightCenterX - kHoleHalf;
    const float z0 = kLightCenterZ - kHoleHalf, z1 = kLightCenterZ + kHoleHalf;
    return {cornell(x0, y, z0), cornell(x0, y, z1), cornell(x1, y, z1), cornell(x1, y, z0)};
}

}  // namespace

Scene cornell_box() {
    Scene scene;
    scene.name = "cornell";
    Builder b(scene);
    // Albedos from scene_info.json (the classic Cornell reflectances, linear RGB).
    const uint32_t white = b.material("cornell_white", {0.725f, 0.71f, 0.68f});
    const uint32_t red = b.material("cornell_red", {0.63f, 0.065f, 0.05f});
    const uint32_t green = b.material("cornell_green", {0.14f, 0.45f, 0.091f});
    const uint32_t exterior = b.material("exterior", {0.0f, 0.0f, 0.0f});

    const glm::vec3 up(0, 1, 0), down(0, -1, 0);
    const glm::vec3 into_box(0, 0, 1);  // from the back wall towards the open front (+Z)

    b.mesh("cornell_room");
    b.use(white);
    b.quad(cornell(552.8f, 0, 0), cornell(0, 0, 0), cornell(0, 0, 559.2f),
           cornell(549.6f, 0, 559.2f), up);  // floor
    b.quad(cornell(549.6f, 0, 559.2f), cornell(0, 0, 559.2f), cornell(0, 548.8f, 559.2f),
           cornell(556.0f, 548.8f, 559.2f), into_box);  // back wall
    ceiling_with_hole(b,
                      {cornell(556.0f, 548.8f, 0), cornell(556.0f, 548.8f, 559.2f),
                       cornell(0, 548.8f, 559.2f), cornell(0, 548.8f, 0)},
                      hole_corners(548.8f), down);
    b.use(red);  // left wall (glTF -X), facing +X
    b.quad(cornell(552.8f, 0, 0), cornell(549.6f, 0, 559.2f), cornell(556.0f, 548.8f, 559.2f),
           cornell(556.0f, 548.8f, 0), {1, 0, 0});
    b.use(green);  // right wall (glTF +X), facing -X
    b.quad(cornell(0, 0, 559.2f), cornell(0, 0, 0), cornell(0, 548.8f, 0),
           cornell(0, 548.8f, 559.2f), {-1, 0, 0});

    // The blocks' published faces: top, then four sides; no bottoms (they stand on the floor).
    const auto block = [&](const char* name, float height, std::array<glm::vec2, 4> top_xz) {
        b.mesh(name);
        b.use(white);
        glm::vec3 center(0.0f);
        for (const glm::vec2& p : top_xz) center += cornell(p.x, 0, p.y) / 4.0f;
        b.quad(cornell(top_xz[0].x, height, top_xz[0].y), cornell(top_xz[1].x, height, top_xz[1].y),
               cornell(top_xz[2].x, height, top_xz[2].y), cornell(top_xz[3].x, height, top_xz[3].y),
               up);
        return center;
    };
    const auto block_side = [&](glm::vec3 center, float height, glm::vec2 p, glm::vec2 q) {
        const glm::vec3 a = cornell(p.x, 0, p.y), d = cornell(q.x, 0, q.y);
        const glm::vec3 mid = (a + d) * 0.5f;
        b.quad(a, cornell(p.x, height, p.y), cornell(q.x, height, q.y), d,
               glm::vec3(mid.x - center.x, 0.0f, mid.z - center.z));
    };
    {
        const float h = 165.0f;
        const glm::vec3 c =
            block("short_block", h, {{{130, 65}, {82, 225}, {240, 272}, {290, 114}}});
        block_side(c, h, {290, 114}, {240, 272});
        block_side(c, h, {130, 65}, {290, 114});
        block_side(c, h, {82, 225}, {130, 65});
        block_side(c, h, {240, 272}, {82, 225});
    }
    {
        const float h = 330.0f;
        const glm::vec3 c =
            block("tall_block", h, {{{423, 247}, {265, 296}, {314, 456}, {472, 406}}});
        block_side(c, h, {423, 247}, {472, 406});
        block_side(c, h, {472, 406}, {314, 456});
        block_side(c, h, {314, 456}, {265, 296});
        block_side(c, h, {265, 296}, {423, 247});
    }

    // The exterior shell: back, left, right and top (with the same hole) 5 mm outside the box,
    // facing away from it. Albedo 0, so a sun shining on the outside injects nothing.
    b.mesh("exterior_shell");
    b.use(exterior);
    {
        const float x_left = 556.0f + kShell, x_right = -kShell;  // published x
        const float y_low = -kShell, y_top = 548.8f + kShell, z_back = 559.2f + kShell;
        b.quad(cornell(x_right, y_top, z_back), cornell(x_left, y_top, z_back),
               cornell(x_left, y_low, z_back), cornell(x_right, y_low, z_back), {0, 0, -1});
        b.quad(cornell(x_left, y_low, 0), cornell(x_left, y_low, z_back),
               cornell(x_left, y_top, z_back), cornell(x_left, y_top, 0), {-1, 0, 0});
        b.quad(cornell(x_right, y_top, 0), cornell(x_right, y_top, z_back),
               cornell(x_right, y_low, z_back), cornell(x_right, y_low, 0), {1, 0, 0});
        ceiling_with_hole(b,
                          {cornell(x_left, y_top, 0), cornell(x_left, y_top, z_back),
                           cornell(x_right, y_top, z_back), cornell(x_right, y_top, 0)},
                          hole_corners(y_top), up);
    }

    DirectionalLight sun;
    sun.name = "Sun";
    // 70 degrees elevation, as in scene_info.json (direction_of_travel_gltf_yup).
    sun.direction = glm::normalize(glm::vec3(-0.33682409f, -0.93969262f, 0.05939117f));
    sun.color = glm::vec3(1.0f);
    sun.irradiance = kPi;  // a white Lambert surface facing the sun has radiance 1
    scene.lights.push_back(sun);

    Camera camera;
    camera.name = "Camera";
    camera.position = {0.0f, 0.273f, 0.8f};
    camera.forward = {0.0f, 0.0f, -1.0f};
    camera.up = {0.0f, 1.0f, 0.0f};
    // A 35 mm lens on a 25 mm (vertical-fit) sensor: 39.3076 degrees.
    camera.vertical_fov = 2.0f * std::atan(12.5f / 35.0f);
    camera.aspect = 4.0f / 3.0f;
    camera.znear = 0.01f;
    camera.zfar = 10.0f;
    scene.cameras.push_back(camera);

    b.finish();
    return scene;
}

namespace {

// ---- Atrium ---------------------------------------------------------------------------------
//
// Plan (metres): the open courtyard is x in [-15, 15], z in [-7, 7], floor y = 0, roofline
// y = 13. Along each long side (z = +-7) stands a 0.5 m thick arcade facade with 9 bays (pitch
// 30/9 m) on two storeys, and behind it a 4 m deep gallery (|z| in [7.5, 11.5]) closed by a
// 0.5 m outer wall (|z| in [11.5, 12]); end walls close x = +-15 (0.5 m thick, |z| <= 12).
//   ground storey: plinths and 12-sided columns (r 0.3 m), capitals, round arches springing at
//     3.8 m (span 2.63 m, crown 5.12 m), facade up to 5.6 m; the upper floor slab 5.6 - 6.0 m
//     roofs the ground gallery.
//   upper storey: parapets 1 m high between 12-sided columns (r 0.25 m), arches springing at
//     8.65 m (crown 9.97 m), facade up to 10.4 m; a solid attic block 10.4 - 13 m over the
//     gallery.
//   curtains: four per side in bays 1, 3, 5, 7, 2.2 m wide, hung 0.3 m in front of the facade
//     from the upper gallery's parapet height (7 m) down to 1.2 m, with folds and their hem
//     drifting out into the courtyard; colours cycle red, green, blue, but the sunlit arcade's
//     bay 3 has a sheer saffron cloth that passes 60 % of its light (translucency).
// Sun: 60 degrees elevation, travelling towards +Z and 20 degrees towards +X, so the north
// (+Z) arcade faces it and the south arcade is in shadow; the shadow of the south roofline
// covers the courtyard floor for z < ~0. Irradiance 2 pi W/m^2: a white surface facing the sun
// has radiance 2, the sunlit floor (albedo 0.45) about 0.78, a pleasant exposure at 1.0 that
// still leaves room for the bounce light in the shadowed half.
// Camera: at (-13, 1.7, 0) near the west end, looking along +X, 10 degrees up, 60 degrees
// vertical FOV, aspect from the render target.
// Outward faces of the outer and end walls (which nothing inside can see) have albedo 0: the
// sunlit south outer face would otherwise leak light through 0.5 m of wall in a propagation
// volume.

constexpr float kHalfLength = 15.0f;     // courtyard and galleries along X
constexpr float kCourtHalfWidth = 7.0f;  // courtyard along Z
constexpr float kFacadeDepth = 0.5f;
constexpr float kGalleryDepth = 4.0f;
constexpr float kWall = 0.5f;
constexpr float kRoof = 13.0f;
constexpr int kBays = 9;
constexpr float kPierHalf = 0.35f;  // half width of the masonry above a column
constexpr int kArchSegments = 16;
constexpr int kColumnSides = 12;

struct Storey {
    float floor;       // where the columns stand
    float plinth;      // plinth height (0: none)
    float column_top;  // shaft top, capital bottom
    float spring;      // capital top, where the arches spring
    float top;         // top of the facade band
    float column_radius;
    float capital_half;  // half size of the capital along X
};

struct Materials {
    uint32_t stone, column, floor, exterior;
    std::array<uint32_t, 3> curtains;
    uint32_t sheer;  // the translucent one
};

float bay_left(int bay) {
    return -kHalfLength + float(bay) * (2.0f * kHalfLength / float(kBays));
}

// One facade storey on side `s` (+1: north, z > 0; -1: south).
void arcade_storey(Builder& b, const Materials& m, float s, const Storey& st, bool parapet) {
    const float z_front = s * kCourtHalfWidth;                  // faces the courtyard
    const float z_back = s * (kCourtHalfWidth + kFacadeDepth);  // faces the gallery
    const float z_mid = (z_front + z_back) * 0.5f;
    const float z_lo = std::min(z_front, z_back), z_hi = std::max(z_front, z_back);
    const glm::vec3 to_court(0, 0, -s), to_gallery(0, 0, s);
    const uint32_t front_face = s > 0 ? kNegZ : kPosZ, back_face = s > 0 ? kPosZ : kNegZ;

    // Supports: half piers against the end walls and columns between the bays.
    b.use(m.stone);
    b.box({-kHalfLength, st.floor, z_lo}, {-kHalfLength + kPierHalf, st.spring, z_hi},
          kPosX | front_face | back_face);
    b.box({kHalfLength - kPierHalf, st.floor, z_lo}, {kHalfLength, st.spring, z_hi},
          kNegX | front_face | back_face);
    for (int k = 1; k < kBays; ++k) {
        const float x = bay_left(k);
        b.use(m.column);
        if (st.plinth > 0.0f) {
            const float h = st.column_radius + 0.12f;
            b.box({x - h, st.floor, z_mid - h}, {x + h, st.floor + st.plinth, z_mid + h},
                  kAllFaces & ~kNegY);
        }
        b.column({x, z_mid}, st.column_radius, kColumnSides, st.floor + st.plinth, st.column_top);
        const float cz = kFacadeDepth * 0.5f + 0.05f;
        b.box({x - st.capital_half, st.column_top, z_mid - cz},
              {x + st.capital_half, st.spring, z_mid + cz});
    }

    // The facade band above the supports: piers over each support and a round arch per bay.
    b.use(m.stone);
    for (int k = 0; k <= kBays; ++k) {
        const float x = bay_left(k);
        const float x0 = std::max(x - kPierHalf, -kHalfLength);
        const float x1 = std::min(x + kPierHalf, kHalfLength);
        b.quad({x0, st.spring, z_front}, {x1, st.spring, z_front}, {x1, st.top, z_front},
               {x0, st.top, z_front}, to_court);
        b.quad({x0, st.spring, z_back}, {x1, st.spring, z_back}, {x1, st.top, z_back},
               {x0, st.top, z_back}, to_gallery);
    }
    for (int bay = 0; bay < kBays; ++bay) {
        const float xl = bay_left(bay) + kPierHalf, xr = bay_left(bay + 1) - kPierHalf;
        const float cx = (xl + xr) * 0.5f, r = (xr - xl) * 0.5f;
        for (int i = 0; i < kArchSegments; ++i) {
            const float t0 = kPi * (1.0f - float(i) / kArchSegments);
            const float t1 = kPi * (1.0f - float(i + 1) / kArchSegments);
            const glm::vec2 p0(cx + r * std::cos(t0), st.spring + r * std::sin(t0));
            const glm::vec2 p1(cx + r * std::cos(t1), st.spring + r * std::sin(t1));
            for (float z : {z_front, z_back}) {
                b.quad({p0.x, p0.y, z}, {p1.x, p1.y, z}, {p1.x, st.top, z}, {p0.x, st.top, z},
                       z == z_front ? to_court : to_gallery);
            }
            // The intrados faces the arch's centre.
            const glm::vec2 mid = (p0 + p1) * 0.5f;
            b.quad({p0.x, p0.y, z_front}, {p1.x, p1.y, z_front}, {p1.x, p1.y, z_back},
                   {p0.x, p0.y, z_back}, glm::vec3(cx - mid.x, st.spring - mid.y, 0.0f));
        }
    }

    if (parapet) {
        const float height = 1.0f, half = 0.15f;
        for (int bay = 0; bay < kBays; ++bay) {
            const bool west_end = bay == 0, east_end = bay == kBays - 1;
            const float x0 = west_end ? -kHalfLength + kPierHalf : bay_left(bay) + 0.3f;
            const float x1 = east_end ? kHalfLength - kPierHalf : bay_left(bay + 1) - 0.3f;
            uint32_t faces = kAllFaces & ~kNegY;
            if (west_end) faces &= ~kNegX;
            if (east_end) faces &= ~kPosX;
            b.box({x0, st.floor, z_mid - half}, {x1, st.floor + height, z_mid + half}, faces);
        }
    }
}

// A curtain: a thin (2 cm) folded cloth slab, closed, normals outward.
void curtain(Builder& b, float s, float center_x) {
    const float width = 2.2f, top = 7.0f, bottom = 1.2f, thickness = 0.02f;
    const int cols = 25, rows = 9;
    const float z_front = s * kCourtHalfWidth;
    auto surface = [&](int r, int c, float offset) {
        const float u = float(c) / float(cols - 1), v = float(r) / float(rows - 1);
        const float folds = 0.08f * std::sin(2.0f * kPi * 3.0f * u) * (0.3f + 0.7f * v);
        const float out = 0.3f + 0.35f * v * v + folds;  // distance in front of the facade
        return glm::vec3(center_x - width * 0.5f + u * width, top - v * (top - bottom),
                         z_front - s * (out - offset));
    };
    std::vector<std::vector<glm::vec3>> front(rows), back(rows);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            front[size_t(r)].push_back(surface(r, c, 0.0f));
            back[size_t(r)].push_back(surface(r, c, thickness));
        }
    }
    b.sheet(front, {0, 0, -s});
    b.sheet(back, {0, 0, s});
    // The cloth's edges, each strip facing away from the sheet.
    for (int r = 0; r + 1 < rows; ++r) {
        const size_t r0 = size_t(r), r1 = size_t(r + 1), cl = size_t(cols - 1);
        b.quad(front[r0][0], front[r1][0], back[r1][0], back[r0][0], {-1, 0, 0});
        b.quad(front[r0][cl], front[r1][cl], back[r1][cl], back[r0][cl], {1, 0, 0});
    }
    for (int c = 0; c + 1 < cols; ++c) {
        const size_t c0 = size_t(c), c1 = size_t(c + 1), rl = size_t(rows - 1);
        b.quad(front[rl][c0], front[rl][c1], back[rl][c1], back[rl][c0], {0, -1, 0});
        b.quad(front[0][c0], front[0][c1], back[0][c1], back[0][c0], {0, 1, 0});
    }
}

}  // namespace

Scene atrium() {
    Scene scene;
    scene.name = "atrium";
    Builder b(scene);
    Materials m{};
    m.stone = b.material("stone", {0.62f, 0.57f, 0.48f});
    m.column = b.material("column_stone", {0.68f, 0.64f, 0.56f});
    // Polished stone: its glossy reflections of the arcades show with --glossy on.
    m.floor = b.material("floor", {0.45f, 0.43f, 0.40f}, 0.2f);
    m.exterior = b.material("exterior", {0.0f, 0.0f, 0.0f});
    m.curtains = {b.material("curtain_red", {0.7f, 0.05f, 0.05f}),
                  b.material("curtain_green", {0.05f, 0.6f, 0.1f}),
                  b.material("curtain_blue", {0.05f, 0.1f, 0.7f})};
    // A sheer saffron cloth that passes 60 % of the light on it, tinted (--translucency on).
    m.sheer = b.material("curtain_sheer", {0.9f, 0.55f, 0.1f});
    scene.materials[m.sheer].transmission = 0.6f;
    scene.materials[m.sheer].transmission_color = {0.95f, 0.5f, 0.05f};

    const float gallery_back = kCourtHalfWidth + kFacadeDepth + kGalleryDepth;  // 11.5
    const float outer = gallery_back + kWall;                                   // 12

    b.mesh("floor");
    b.use(m.floor);
    b.quad({-kHalfLength, 0, -gallery_back}, {-kHalfLength, 0, gallery_back},
           {kHalfLength, 0, gallery_back}, {kHalfLength, 0, -gallery_back}, {0, 1, 0});

    b.mesh("end_walls");
    b.use(m.stone);
    b.box({-kHalfLength - kWall, 0, -outer}, {-kHalfLength, kRoof, outer}, kPosX | kPosY);
    b.box({kHalfLength, 0, -outer}, {kHalfLength + kWall, kRoof, outer}, kNegX | kPosY);
    b.use(m.exterior);
    b.box({-kHalfLength - kWall, 0, -outer}, {-kHalfLength, kRoof, outer}, kNegX | kNegZ | kPosZ);
    b.box({kHalfLength, 0, -outer}, {kHalfLength + kWall, kRoof, outer}, kPosX | kNegZ | kPosZ);

    b.mesh("outer_walls");
    b.use(m.stone);
    b.box({-kHalfLength, 0, gallery_back}, {kHalfLength, kRoof, outer}, kNegZ | kPosY);
    b.box({-kHalfLength, 0, -outer}, {kHalfLength, kRoof, -gallery_back}, kPosZ | kPosY);
    b.use(m.exterior);
    b.box({-kHalfLength, 0, gallery_back}, {kHalfLength, kRoof, outer}, kPosZ);
    b.box({-kHalfLength, 0, -outer}, {kHalfLength, kRoof, -gallery_back}, kNegZ);

    const Storey ground{0.0f, 0.3f, 3.45f, 3.8f, 5.6f, 0.3f, 0.42f};
    const Storey upper{6.0f, 0.0f, 8.4f, 8.65f, 10.4f, 0.25f, 0.36f};
    for (float s : {1.0f, -1.0f}) {
        b.mesh(s > 0 ? "arcade_north" : "arcade_south");
        arcade_storey(b, m, s, ground, false);
        arcade_storey(b, m, s, upper, true);
        // Upper floor slab (roofs the ground gallery) and attic block (roofs the upper one), from
        // the facade's front to the outer wall.
        const float z0 = s * kCourtHalfWidth, z1 = s * gallery_back;
        const uint32_t front = s > 0 ? kNegZ : kPosZ;
        b.use(m.stone);
        b.box({-kHalfLength, ground.top, std::min(z0, z1)},
              {kHalfLength, upper.floor, std::max(z0, z1)}, front | kNegY | kPosY);
        b.box({-kHalfLength, upper.top, std::min(z0, z1)}, {kHalfLength, kRoof, std::max(z0, z1)},
              front | kNegY | kPosY);
    }

    b.mesh("curtains");
    int colour = 0;
    for (float s : {1.0f, -1.0f}) {
        for (int bay = 1; bay < kBays; bay += 2) {
            // The sunlit arcade's third curtain is the sheer one.
            const bool sheer = s > 0.0f && bay == 3;
            b.use(sheer ? m.sheer : m.curtains[size_t(colour % 3)]);
            ++colour;
            curtain(b, s, (bay_left(bay) + bay_left(bay + 1)) * 0.5f);
        }
    }

    DirectionalLight sun;
    sun.name = "Sun";
    const float elevation = glm::radians(60.0f), azimuth = glm::radians(20.0f);
    sun.direction =
        glm::normalize(glm::vec3(std::cos(elevation) * std::sin(azimuth), -std::sin(elevation),
                                 std::cos(elevation) * std::cos(azimuth)));
    sun.color = glm::vec3(1.0f);
    sun.irradiance = kPi;  // white facing the sun: radiance 1, sunlit floor ~0.4 (exposure 1)
    scene.lights.push_back(sun);

    Camera camera;
    camera.name = "Camera";
    const float pitch = glm::radians(10.0f);
    camera.position = {-13.0f, 1.7f, 0.0f};
    camera.forward = {std::cos(pitch), std::sin(pitch), 0.0f};
    camera.up = {-std::sin(pitch), std::cos(pitch), 0.0f};
    camera.vertical_fov = glm::radians(60.0f);
    camera.aspect = 0.0f;
    camera.znear = 0.05f;
    camera.zfar = 100.0f;
    scene.cameras.push_back(camera);

    b.finish();
    return scene;
}

std::vector<std::string> builtin_scene_names() {
    return {"atrium", "cornell"};
}

Scene make_builtin_scene(std::string_view name) {
    if (name == "atrium") return atrium();
    if (name == "cornell") return cornell_box();
    std::string names;
    for (const std::string& n : builtin_scene_names()) names += (names.empty() ? "" : ", ") + n;
    fail("unknown built-in scene '{}' (built-in scenes: {})", name, names);
}

}  // namespace eng::scene
