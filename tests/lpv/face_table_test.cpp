// The 30-face propagation table of lpv_math.h against the geometry it stands for, and proof that
// the checks catch the component-wise-rotation bug of public implementations.
//
// Geometry (cell size 1, source cell centred at the origin, destination centred at d): the front
// face is the unit square centred at 1.5 d with normal d; a side face with tangent t (an axis
// perpendicular to d) is the unit square centred at d + 0.5 t with normal t, spanning 0.5..1.5
// along d. From the source centre these 30 squares tile the sphere exactly once.
#include <lpv/lpv_math.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "lpv_test_util.hpp"

namespace {

namespace sh = lpv::shared;

struct Face {
    glm::vec3 dir{0.0f};
    glm::vec3 normal{0.0f};
    float solid_angle = 0.0f;
};

struct FaceTable {
    std::array<glm::vec3, 6> d{};
    std::array<std::array<Face, 5>, 6> faces{};
};

FaceTable shared_table() {
    FaceTable t;
    for (int i = 0; i < 6; ++i) {
        t.d[i] = sh::neighbour_dir(i);
        for (int f = 0; f < 5; ++f)
            t.faces[i][f] = {sh::face_dir(i, f), sh::face_normal(i, f), sh::face_solid_angle(f)};
    }
    return t;
}

// The public-implementation bug: the side directions come from a table of tangents made for the
// +Z neighbour, (+-1, 0, 0) and (0, +-1, 0), "rotated" by multiplying them component-wise with d.
// For +-Z every product is zero (all four sides collapse onto d); for +-X and +-Y two of the four
// tangents vanish and the other two become +-d instead of perpendicular to it.
FaceTable componentwise_rotation_table() {
    FaceTable t = shared_table();
    const std::array<glm::vec3, 4> tangents = {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0),
                                               glm::vec3(0, 1, 0), glm::vec3(0, -1, 0)};
    for (int i = 0; i < 6; ++i) {
        for (int f = 1; f < 5; ++f) {
            const glm::vec3 t_bad = t.d[i] * tangents[f - 1];  // component-wise: the bug
            t.faces[i][f].dir = (2.0f * t.d[i] + t_bad) * sh::LPV_INV_SQRT5;
            t.faces[i][f].normal = t_bad;
        }
    }
    return t;
}

bool is_axis(glm::vec3 v) {
    int ones = 0, zeros = 0;
    for (int a = 0; a < 3; ++a) {
        if (std::abs(std::abs(v[a]) - 1.0f) < 1e-6f) ++ones;
        if (std::abs(v[a]) < 1e-6f) ++zeros;
    }
    return ones == 1 && zeros == 2;
}

// A unit square in space: centre, plane normal and two in-plane edge axes.
struct Square {
    glm::dvec3 centre, normal, e1, e2;
};

// The cell face that table entry (i, f) claims to be, from d and its normal; false when the normal
// does not name a face of the destination cell.
bool face_square(const FaceTable& t, int i, int f, Square& sq) {
    const glm::vec3 d = t.d[i];
    const glm::vec3 nrm = t.faces[i][f].normal;
    if (!is_axis(nrm)) return false;
    if (f == 0) {
        if (glm::dot(nrm, d) < 0.5f) return false;
        sq.centre = 1.5 * glm::dvec3(d);
    } else {
        if (std::abs(glm::dot(nrm, d)) > 1e-6f) return false;
        sq.centre = glm::dvec3(d) + 0.5 * glm::dvec3(nrm);
    }
    sq.normal = glm::dvec3(nrm);
    // Any two axes perpendicular to the plane normal span the square.
    const int axis = std::abs(nrm.x) > 0.5f ? 0 : (std::abs(nrm.y) > 0.5f ? 1 : 2);
    sq.e1 = glm::dvec3(0.0);
    sq.e2 = glm::dvec3(0.0);
    sq.e1[(axis + 1) % 3] = 1.0;
    sq.e2[(axis + 2) % 3] = 1.0;
    return true;
}

// Solid angle of a square seen from the origin: integral over the square of <r, n> / |r|^3,
// composite Simpson in both directions (the integrand is smooth there: error ~1e-10).
double numerical_solid_angle(const Square& sq) {
    const int m = 120;  // even
    const double h = 1.0 / m;
    double sum = 0.0;
    for (int a = 0; a <= m; ++a) {
        const double wa = (a == 0 || a == m) ? 1.0 : (a % 2 ? 4.0 : 2.0);
        for (int b = 0; b <= m; ++b) {
            const double wb = (b == 0 || b == m) ? 1.0 : (b % 2 ? 4.0 : 2.0);
            const glm::dvec3 p = sq.centre + (a * h - 0.5) * sq.e1 + (b * h - 0.5) * sq.e2;
            const double r = glm::length(p);
            sum += wa * wb * std::abs(glm::dot(p, sq.normal)) / (r * r * r);
        }
    }
    return sum * h * h / 9.0;
}

bool ray_hits(const Square& sq, glm::dvec3 w) {
    const double denom = glm::dot(w, sq.normal);
    if (std::abs(denom) < 1e-12) return false;
    const double s = glm::dot(sq.centre, sq.normal) / denom;
    if (s <= 0.0) return false;
    const glm::dvec3 q = s * w - sq.centre;
    return std::abs(glm::dot(q, sq.e1)) <= 0.5 && std::abs(glm::dot(q, sq.e2)) <= 0.5;
}

std::string name(int i, int f) {
    return fmt::format("neighbour {} face {}", i, f);
}

// Every property the propagation relies on; one message per violation, empty when the table is
// right.
std::vector<std::string> check_face_table(const FaceTable& t) {
    std::vector<std::string> problems;
    // Every check is written "not within", so that a NaN is reported too.
    auto report = [&](std::string msg) { problems.push_back(std::move(msg)); };
    const std::array<glm::vec3, 6> axes = {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0),
                                           glm::vec3(0, 1, 0), glm::vec3(0, -1, 0),
                                           glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)};
    std::vector<Square> squares;
    double total = 0.0;
    for (int i = 0; i < 6; ++i) {
        if (t.d[i] != axes[i]) report(fmt::format("neighbour {} is not +X,-X,+Y,-Y,+Z,-Z", i));
        for (int f = 0; f < 5; ++f) {
            const Face& face = t.faces[i][f];
            total += face.solid_angle;
            if (!(std::abs(glm::length(face.dir) - 1.0f) <= 1e-5f))
                report(fmt::format("{}: direction is not unit (length {})", name(i, f),
                                   glm::length(face.dir)));
            Square sq;
            if (!face_square(t, i, f, sq)) {
                report(
                    fmt::format("{}: normal ({}, {}, {}) does not name a face of the "
                                "destination cell",
                                name(i, f), face.normal.x, face.normal.y, face.normal.z));
                continue;
            }
            squares.push_back(sq);
            const glm::dvec3 to_centre = glm::normalize(sq.centre);
            if (!(glm::length(glm::dvec3(face.dir) - to_centre) <= 1e-6))
                report(fmt::format("{}: direction is not the direction to the face centre",
                                   name(i, f)));
            const double numeric = numerical_solid_angle(sq);
            if (!(std::abs(face.solid_angle - numeric) <= 1e-6))
                report(fmt::format("{}: solid angle {:.10f}, numerical {:.10f}", name(i, f),
                                   face.solid_angle, numeric));
        }
        // The 4 sides: normals perpendicular to d and 4 distinct directions.
        for (int f = 1; f < 5; ++f) {
            if (!(std::abs(glm::dot(t.faces[i][f].normal, t.d[i])) <= 1e-6f))
                report(fmt::format("{}: side normal is not perpendicular to d", name(i, f)));
            for (int g = f + 1; g < 5; ++g)
                if (glm::length(t.faces[i][f].normal - t.faces[i][g].normal) < 1e-3f)
                    report(
                        fmt::format("neighbour {}: sides {} and {} have the same normal", i, f, g));
        }
    }
    if (!(std::abs(total - 4.0 * std::numbers::pi) <= 1e-5))
        report(fmt::format("solid angles sum to {:.8f}, not 4 pi", total));

    for (int a = 0; a < 30; ++a)
        for (int b = a + 1; b < 30; ++b)
            if (glm::length(t.faces[a / 5][a % 5].dir - t.faces[b / 5][b % 5].dir) < 1e-3f)
                report(fmt::format("{} and {} have the same direction", name(a / 5, a % 5),
                                   name(b / 5, b % 5)));

    // The faces must tile the sphere: every direction crosses exactly one of them.
    std::mt19937 rng(5);
    int bad = 0;
    for (int s = 0; s < 20000; ++s) {
        const glm::dvec3 w = lpv::test::random_unit_d(rng);
        int hits = 0;
        for (const Square& sq : squares) hits += ray_hits(sq, w) ? 1 : 0;
        if (hits != 1) ++bad;
    }
    if (bad > 0) report(fmt::format("{} of 20000 directions do not cross exactly one face", bad));
    return problems;
}

TEST(FaceTable, SharedTablePassesEveryGeometricCheck) {
    const std::vector<std::string> problems = check_face_table(shared_table());
    EXPECT_TRUE(problems.empty()) << fmt::format("{}", fmt::join(problems, "\n"));
}

TEST(FaceTable, ComponentwiseRotationBugFailsTheChecks) {
    const std::vector<std::string> problems = check_face_table(componentwise_rotation_table());
    ASSERT_FALSE(problems.empty());
    // Specifically: collapsed (non-unit, coinciding) side directions and missing tangents.
    auto mentions = [&](const std::string& what) {
        for (const std::string& p : problems)
            if (p.find(what) != std::string::npos) return true;
        return false;
    };
    EXPECT_TRUE(mentions("not unit"));
    EXPECT_TRUE(mentions("same direction"));
    EXPECT_TRUE(mentions("does not name a face"));
}

TEST(FaceTable, PublishedSideSolidAngleTypoFailsTheChecks) {
    // LPV.md and public code quote 0.4234413544 for the side face; the face measures 0.4234313544.
    FaceTable t = shared_table();
    for (auto& faces : t.faces)
        for (int f = 1; f < 5; ++f) faces[f].solid_angle = 0.4234413544f;
    EXPECT_FALSE(check_face_table(t).empty());
}

TEST(FaceTable, SolidAnglesMatchClosedForms) {
    const double front = 4.0 * std::asin(0.1);
    auto corner = [](double a, double b, double h) {
        return std::atan(a * b / (h * std::sqrt(h * h + a * a + b * b)));
    };
    const double side = 2.0 * (corner(1.5, 0.5, 0.5) - corner(0.5, 0.5, 0.5));
    EXPECT_NEAR(sh::face_solid_angle(0), front, 1e-7);
    EXPECT_NEAR(sh::face_solid_angle(1), side, 1e-7);
    EXPECT_NEAR(6.0 * front + 24.0 * side, 4.0 * std::numbers::pi, 1e-12);
}

TEST(FaceTable, PencilsAreTheMeanDirectionOfTheLightCrossingEachFace) {
    // Integrate w over each face's solid angle (the face as seen from the source's centre, cell
    // size 1, source at the origin, destination centred at d): front face x = 1.5, side face
    // y = 0.5, both spanning [-0.5, 0.5] across. The pencil is that integral over the solid angle.
    auto pencil = [](bool front) {
        const int n = 800;
        glm::dvec3 sum(0.0);
        double solid = 0.0;
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                const double a = -0.5 + (i + 0.5) / n, b = -0.5 + (j + 0.5) / n;
                const glm::dvec3 p = front ? glm::dvec3(1.5, a, b) : glm::dvec3(1.0 + a, 0.5, b);
                const double r = glm::length(p);
                const double dw = std::abs(front ? p.x : p.y) / (r * r * r) / double(n * n);
                solid += dw;
                sum += p / r * dw;
            }
        }
        return std::pair{sum / solid, solid};
    };
    const auto [front, front_solid] = pencil(true);
    const auto [side, side_solid] = pencil(false);
    EXPECT_NEAR(front_solid, sh::LPV_FRONT_SOLID_ANGLE, 1e-6);
    EXPECT_NEAR(side_solid, sh::LPV_SIDE_SOLID_ANGLE, 1e-6);
    // Neighbour 0 is +X; its side face 1 has tangent +u = +Y.
    const glm::vec3 f = sh::face_pencil(0, 0), s = sh::face_pencil(0, 1);
    EXPECT_NEAR(f.x, front.x, 1e-6);
    EXPECT_NEAR(glm::length(glm::vec2(f.y, f.z)), 0.0f, 1e-7f);
    EXPECT_NEAR(s.x, side.x, 1e-6);
    EXPECT_NEAR(s.y, side.y, 1e-6);
    EXPECT_NEAR(s.z, 0.0f, 1e-7f);
    // Pencils tile like the faces: their solid-angle-weighted sum over all 30 faces vanishes.
    glm::dvec3 total(0.0);
    for (int i = 0; i < 6; ++i)
        for (int k = 0; k < 5; ++k)
            total += glm::dvec3(sh::face_pencil(i, k)) * double(sh::face_solid_angle(k));
    EXPECT_NEAR(glm::length(total), 0.0, 1e-6);
}

TEST(FaceTable, NeighbourBasisIsRightHandedAndOrthonormal) {
    for (int i = 0; i < 6; ++i) {
        const glm::vec3 d = sh::neighbour_dir(i), u = sh::neighbour_u(i), v = sh::neighbour_v(i);
        EXPECT_EQ(glm::ivec3(d), sh::neighbour_offset(i));
        EXPECT_FLOAT_EQ(glm::dot(d, u), 0.0f);
        EXPECT_FLOAT_EQ(glm::dot(d, v), 0.0f);
        EXPECT_FLOAT_EQ(glm::dot(u, v), 0.0f);
        EXPECT_FLOAT_EQ(glm::length(u), 1.0f);
        EXPECT_FLOAT_EQ(glm::length(v), 1.0f);
        EXPECT_FLOAT_EQ(glm::dot(glm::cross(d, u), v), 1.0f);
    }
}

TEST(FaceTable, DirectionsAreCentrallySymmetricSoFirstMomentVanishes) {
    // sum_f W_f w_f = 0: why the 30-point rule integrates every linear function exactly.
    glm::dvec3 moment(0.0);
    for (int i = 0; i < 6; ++i)
        for (int f = 0; f < 5; ++f)
            moment += double(sh::face_solid_angle(f)) * glm::dvec3(sh::face_dir(i, f));
    EXPECT_LT(glm::length(moment), 1e-6);
}

TEST(FaceTable, FaceWeightsGiveEveryFacesSampleAndReprojectionVector) {
    // The GPU's step (propagate.glsl, add_neighbour) uses the weights of d and the tangent in
    // place of the vectors: they must be the same vectors for every neighbour, face and step.
    for (int mode : {sh::LPV_PROPAGATION_STANDARD, sh::LPV_PROPAGATION_PENCIL,
                     sh::LPV_PROPAGATION_DIRECTION_PRESERVING}) {
        for (int i = 0; i < 6; ++i) {
            for (int f = 0; f < 5; ++f) {
                SCOPED_TRACE(fmt::format("mode {}, neighbour {}, face {}", mode, i, f));
                const glm::vec3 d = sh::neighbour_dir(i);
                const glm::vec3 t = f == 0 ? glm::vec3(0.0f) : sh::side_tangent(i, f);
                const glm::vec2 ws = sh::face_sample_weights(f, mode);
                const glm::vec2 wr = sh::reprojection_weights(f, mode);
                const glm::vec3 sampled = ws.x * d + ws.y * t, reprojected = wr.x * d + wr.y * t;
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR(sampled[k], sh::face_sample_dir(i, f, mode)[k], 1e-7f);
                    EXPECT_NEAR(reprojected[k], sh::reprojection_vector(i, f, mode)[k], 1e-7f);
                }
            }
        }
    }
}

}  // namespace
