#include "lpv/settings.hpp"

#include <algorithm>
#include <cmath>

#include "engine/util/error.hpp"
#include "lpv/lpv_math.hpp"

namespace lpv {

namespace {

template <typename E>
struct Named {
    E value;
    const char* name;
};

constexpr Named<Injection> kInjections[] = {{Injection::Compute, "compute"},
                                            {Injection::Graphics, "graphics"}};
constexpr Named<Propagator> kPropagators[] = {
    {Propagator::ComputeGather, "compute-gather"},
    {Propagator::ComputeScatter, "compute-scatter"},
    {Propagator::ComputeScatterSlots, "compute-scatter-slots"},
    {Propagator::GraphicsGather, "graphics-gather"},
    {Propagator::GraphicsScatter, "graphics-scatter"}};
constexpr Named<Atomics> kAtomics[] = {
    {Atomics::Auto, "auto"}, {Atomics::Float, "float"}, {Atomics::FixedPoint, "fixed-point"}};

template <typename E, size_t N>
const char* name_of(const Named<E> (&table)[N], E value) {
    for (const auto& t : table) {
        if (t.value == value) return t.name;
    }
    return "?";
}

template <typename E, size_t N>
E parse(const Named<E> (&table)[N], std::string_view name, const char* what) {
    std::string known;
    for (const auto& t : table) {
        if (name == t.name) return t.value;
        known += (known.empty() ? "" : ", ") + std::string(t.name);
    }
    eng::fail("LPV {} '{}' does not exist; choose {}", what, name, known);
}

template <typename E, size_t N>
std::vector<E> values(const Named<E> (&table)[N]) {
    std::vector<E> out;
    for (const auto& t : table) out.push_back(t.value);
    return out;
}

struct Pairing {
    const char* name;
    Injection injection;
    Propagator propagator;
};

constexpr Pairing kPairings[] = {
    {"compute-gather", Injection::Compute, Propagator::ComputeGather},
    {"compute-scatter", Injection::Compute, Propagator::ComputeScatter},
    {"graphics-gather", Injection::Graphics, Propagator::GraphicsGather},
    {"graphics-scatter", Injection::Graphics, Propagator::GraphicsScatter}};

}  // namespace

const char* to_string(Injection v) {
    return name_of(kInjections, v);
}
const char* to_string(Propagator v) {
    return name_of(kPropagators, v);
}
const char* to_string(Atomics v) {
    return name_of(kAtomics, v);
}
Injection parse_injection(std::string_view name) {
    return parse(kInjections, name, "injection");
}
Propagator parse_propagator(std::string_view name) {
    return parse(kPropagators, name, "propagator");
}
Atomics parse_atomics(std::string_view name) {
    return parse(kAtomics, name, "atomics");
}

const std::vector<Injection>& all_injections() {
    static const std::vector<Injection> all = values(kInjections);
    return all;
}

const std::vector<Propagator>& all_propagators() {
    static const std::vector<Propagator> all = values(kPropagators);
    return all;
}

const std::vector<std::string>& variant_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const Pairing& p : kPairings) n.emplace_back(p.name);
        return n;
    }();
    return names;
}

void apply_variant(Settings& settings, std::string_view variant) {
    for (const Pairing& p : kPairings) {
        if (variant == p.name) {
            settings.injection = p.injection;
            settings.propagator = p.propagator;
            return;
        }
    }
    eng::fail(
        "LPV variant '{}' does not exist; choose compute-gather, compute-scatter, graphics-gather "
        "or graphics-scatter (or pick the injection and the propagator on their own)",
        variant);
}

std::string variant_name(const Settings& settings) {
    for (const Pairing& p : kPairings) {
        if (settings.injection == p.injection && settings.propagator == p.propagator) return p.name;
    }
    return std::string(to_string(settings.injection)) + " injection + " +
           to_string(settings.propagator);
}

void validate(const Settings& s) {
    if (s.cascades < 1 || s.cascades > 8) eng::fail("LPV cascades = {}: choose 1 to 8", s.cascades);
    if (s.grid < 4 || s.grid > 128) {
        eng::fail("LPV grid = {}^3: choose 4 to 128 cells per axis", s.grid);
    }
    if (s.grid * s.cascades > 1024) {
        eng::fail(
            "LPV {} cascades of {}^3 need a {}-texel-wide volume; keep cascades x grid <= 1024",
            s.cascades, s.grid, s.grid * s.cascades);
    }
    if (s.propagations > 256) eng::fail("LPV propagations = {}: choose 0 to 256", s.propagations);
    if (s.rsm_size < 4 || s.rsm_size > 2048 || s.rsm_size * s.cascades > kMaxRsmRowTexels) {
        eng::fail("LPV RSM size = {}^2 per cascade: choose 4 to 2048 (and cascades x size <= {})",
                  s.rsm_size, kMaxRsmRowTexels);
    }
    if (s.rsm_supersample > 16) {
        eng::fail(
            "LPV RSM supersampling = {}: choose 1 to 16 RSM texels per VPL per axis, or 0 "
            "for automatic",
            s.rsm_supersample);
    }
    if (rsm_render_size(s) * s.cascades > kMaxRsmRowTexels) {
        eng::fail(
            "LPV RSM of {}^2 VPLs rendered at {}x supersampling needs a {}-texel-wide tile row for "
            "{} cascades; keep cascades x size x supersampling <= {}",
            s.rsm_size, rsm_supersample(s), rsm_render_size(s) * s.cascades, s.cascades,
            kMaxRsmRowTexels);
    }
    if (!(s.cell_size >= 0.0f) || !std::isfinite(s.cell_size)) {
        eng::fail("LPV cell size = {}: give a positive size in metres, or 0 for automatic",
                  s.cell_size);
    }
    if (!(s.intensity >= 0.0f) || !std::isfinite(s.intensity)) {
        eng::fail("GI intensity = {}: must be a non-negative number", s.intensity);
    }
    // Enums cast from bad integers by a host.
    if (to_string(s.injection) == std::string_view("?") ||
        to_string(s.propagator) == std::string_view("?") ||
        to_string(s.atomics) == std::string_view("?")) {
        eng::fail(
            "LPV settings: injection {}, propagator {} or atomics {} is not one of the enums' "
            "values",
            int(s.injection), int(s.propagator), int(s.atomics));
    }
    if (s.bounces < 1 || s.bounces > 4) {
        eng::fail("LPV bounces = {}: choose 1 (the method's one bounce) to 4", s.bounces);
    }
    if (!(s.fog >= 0.0f && s.fog <= 10.0f)) {
        eng::fail("LPV fog {} (extinction per metre) is not in [0, 10]; 0 turns it off", s.fog);
    }
    if (s.propagation != Propagation::Standard && s.propagation != Propagation::Pencil &&
        s.propagation != Propagation::DirectionPreserving) {
        eng::fail("LPV propagation {} is none of Standard, Pencil and DirectionPreserving",
                  int(s.propagation));
    }
    if (s.format != VolumeFormat::Float16 && s.format != VolumeFormat::Float32) {
        eng::fail("LPV volume format {} is neither Float16 nor Float32", int(s.format));
    }
}

uint32_t rsm_supersample(const Settings& s) {
    if (s.rsm_supersample != 0) return s.rsm_supersample;
    const uint32_t size = std::max(s.rsm_size, 1u);
    uint32_t k = (kRsmAutoRenderSize + size - 1) / size;
    // Within the widest tile row validate() allows.
    while (k > 1 && size * k * std::max(s.cascades, 1u) > kMaxRsmRowTexels) --k;
    return std::max(k, 1u);
}

uint32_t rsm_render_size(const Settings& s) {
    return s.rsm_size * rsm_supersample(s);
}

uint32_t rsm_vpl_slots(const Settings& s) {
    // Against 16 slots, 2k kept the kit's energies within 0.006 at k = 4 (64^2 VPLs) and equal
    // at k = 8 (32^2); k slots were 3 % and 6 % off (tests/truth/README.md).
    const uint32_t k = rsm_supersample(s);
    return k > 1 ? std::min(2u * k, uint32_t(shared::LPV_VPL_MAX_SLOTS)) : 1u;
}

bool same_volumes(const Settings& a, const Settings& b) {
    Settings resolved_like_a = b;
    resolved_like_a.intensity = a.intensity;
    resolved_like_a.damping = a.damping;
    resolved_like_a.emitter_mask = a.emitter_mask;
    resolved_like_a.resolve = a.resolve;
    resolved_like_a.reuse = a.reuse;
    // The fog's density is the fog node's; whether there is fog decides the sun's volume.
    if ((a.fog > 0.0f) == (b.fog > 0.0f)) resolved_like_a.fog = a.fog;
    return a == resolved_like_a;
}

}  // namespace lpv
