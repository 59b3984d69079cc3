// lpv_bench: reproduces the paper's tables 1-3 and figures 3-4 on the current Vulkan device,
// derives per-cell costs and fits, and measures how far each propagation variant is from the
// device's roofline. Writes Markdown, CSV, JSON and PNG plots to --out. See --help.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>

#include "engine/image/image_files.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/scene/gltf.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"
#include "figures.hpp"
#include "paper.hpp"
#include "probes.hpp"
#include "report.hpp"
#include "samples/cli.hpp"
#include "samples/output.hpp"
#include "samples/renderer.hpp"
#include "samples/timing_stats.hpp"

namespace {

using nlohmann::json;
using samples::Summary;

// The paper's four variants (its columns, and figure 4's panels)...
const std::vector<std::string> kVariants{"graphics-gather", "graphics-scatter", "compute-gather",
                                         "compute-scatter"};
// ...and what tables 2 and 3 measure: those, plus compute scatter without atomics.
const std::vector<std::string> kColumns{"graphics-gather", "graphics-scatter", "compute-gather",
                                        "compute-scatter", "compute-scatter-slots"};

// A column is a propagator; its injection is the paper's pairing (compute for the slots).
void configure(samples::RenderSettings& s, const std::string& column) {
    s.lpv.propagator = lpv::parse_propagator(column);
    s.lpv.injection =
        column.starts_with("graphics") ? lpv::Injection::Graphics : lpv::Injection::Compute;
}

std::string propagation_node(const std::string& column) {
    return "lpv.propagate." + column;
}

struct Options {
    bool quick = false;
    std::filesystem::path out = "out/bench";
    uint32_t warmup = 2, frames = 7;
    uint32_t width = 1280, height = 720;
    std::string scene = "atrium";
    std::string device;
    bool validation = false;
    std::vector<int> rsm_sizes{32, 64, 128, 256, 512};
    std::vector<int> propagations{1, 2, 4, 8, 16, 32};
    std::vector<int> lpv_sizes{8, 16, 32, 64};
    std::vector<int> figure_propagations{2, 8, 32};
};

// Per-cell-iteration costs of one propagation pass, from the shaders (lpv/propagate.glsl): the
// fewest bytes it must move if every datum were touched once (a cell's light is 4 volumes, R, G,
// B and the emitter mask: 4 texels of 8 bytes in f16, 64 bytes in the scatters' float buffers),
// and its arithmetic in the pencil step (the default), counted in the shaders' source as the
// compiler sees it (constant weights folded, an FMA 2 flops), per neighbour and channel: the
// source's DC and its band 1 along d, u and v (4), the 5 face intensities from them (13), their
// sum and the two tangent differences (5), the fluxes and their vector along d (6), along u and
// v (2), added to the received sums (4): 34, so 102 for three channels, with the face's
// visibility and the scalar weights (8), the flux sent (3) and the mask that neighbour hands on
// (15): 128 x 6 = 768; then the expansion into coefficients (12), the next volume's
// precompensation (3 x ~21) and the accumulation (16): ~860 flops. (Before the step was
// factored, 1500: 5 faces of 3 full dot products each, 39-45 flops a face.)
// Propagations of the paper's measurements, and of every table here that does not vary them.
constexpr uint32_t kPaperPropagations = 8;

struct PassModel {
    double bytes;
    double flops;
    std::string note;
    // The slot scatter has neither active tiles nor the propagation box: an iteration runs
    // every cell of the cascades (the others, iteration_cells).
    bool every_cell = false;
};

PassModel pass_model(const std::string& variant) {
    constexpr double texel = 8.0, cell = 64.0, flops = 860.0;
    if (variant == "compute-gather" || variant == "graphics-gather") {
        // src 4 texels + GV 1 + next 4 written + accumulation 4 read and 4 written
        return {17 * texel, flops, "src 4 + GV 1 + dst 4 + accum 4 RMW (f16 texels)"};
    }
    if (variant == "compute-scatter-slots") {
        // current cell read, 6 slots of a cell written and read back, next written, accum RMW, GV
        return {cell + 2 * 6 * cell + cell + 2 * cell + texel, flops,
                "cur 64 B + slots 384 W + 384 R + next 64 + accum RMW 128 + GV 8", true};
    }
    if (variant == "compute-scatter") {
        // float buffers: current cell read, next cleared + written, accumulation RMW, GV 1
        return {cell + cell + cell + 2 * cell + texel, flops,
                "cur 64 B + next clear 64 + write 64 + accum RMW 128 + GV 8"};
    }
    // graphics scatter: src 4 texels read, 6 points each blending into next (4) and accum (4)
    return {4 * texel + texel + 6 * 8 * 2 * texel, flops,
            "src 4 + GV 1 + 6 points x 8 blended texels (RMW)"};
}

struct Bench {
    Options o;
    eng::vk::Context& context;
    const eng::scene::Scene& scene;
    samples::Renderer renderer;
    samples::RenderSettings base;

    Bench(const Options& options, eng::vk::Context& c, const eng::scene::Scene& s)
        : o(options), context(c), scene(s), renderer(c, s) {
        base.width = o.width;
        base.height = o.height;
        base.lpv.reuse = false;  // the tables time the GI's nodes in every frame
        // The paper's settings, not the engine's default (16 since the truth kit): table 3, the
        // derived costs, the reuse and extension tables and the figures at the paper's count.
        base.lpv.propagations = kPaperPropagations;
        if (o.quick) {
            base.shadows.resolution = 256;
        }
    }

    // Median and spread per node over o.frames frames after o.warmup, for several
    // configurations measured in interleaved frames (a, b, c, a, b, c, ...): a slowdown of the
    // machine while they run (lavapipe shares the CPU with everything else) then hits them all
    // alike instead of whichever happened to run at that moment.
    // A configuration that this device cannot run (a volume past one of its limits: the engine's
    // eng::Error, raised while the frame's graph is set up, before anything is recorded) is left
    // out of the rest of the measurement, its reason in `unavailable` (indexed like `configs`,
    // empty where it ran), and has no timings.
    std::vector<std::map<std::string, Summary>> measure(
        const std::vector<samples::RenderSettings>& configs) {
        const auto& camera =
            scene.cameras.empty() ? eng::scene::default_camera(scene.bounds()) : scene.cameras[0];
        const eng::scene::DirectionalLight sun =
            scene.lights.empty() ? eng::scene::DirectionalLight{} : scene.lights[0];
        std::vector<samples::TimingStats> stats(configs.size());
        unavailable.assign(configs.size(), std::string());
        for (uint32_t f = 0; f < o.warmup + o.frames; ++f) {
            for (size_t c = 0; c < configs.size(); ++c) {
                if (!unavailable[c].empty()) continue;
                renderer.settings = configs[c];
                try {
                    renderer.render(camera, sun);
                } catch (const eng::Error& e) {
                    if (f > 0) throw;  // it ran before: not a limit of the configuration
                    unavailable[c] = e.what();
                    std::printf("not measured on this device: %s\n", e.what());
                    continue;
                }
                if (f < o.warmup) continue;
                for (const auto& t : renderer.timings()) stats[c].add(t.name, t.ms);
            }
        }
        std::vector<std::map<std::string, Summary>> out(configs.size());
        for (size_t c = 0; c < configs.size(); ++c) {
            for (const auto& n : stats[c].nodes()) out[c][n] = stats[c].node(n);
        }
        return out;
    }
    // The LPV uniforms of one frame rendered with `s` (where its cascades and their
    // propagation boxes lie).
    lpv::Uniforms frame_uniforms(const samples::RenderSettings& s) {
        renderer.settings = s;
        renderer.render(
            scene.cameras.empty() ? eng::scene::default_camera(scene.bounds()) : scene.cameras[0],
            scene.lights.empty() ? eng::scene::DirectionalLight{} : scene.lights[0]);
        return renderer.lpv().uniforms();
    }
    std::vector<std::string> unavailable;  // of the last measure()'s configurations
    std::map<std::string, Summary> measure(const samples::RenderSettings& s) {
        return measure(std::vector{s})[0];
    }
};

// What a fully lit iteration runs: the lanes of the 8 x 8 x 1 tiles (lpv/tiles.glsl, each
// cascade's starting at its box's first cell mod 8, rounded down to 4) that hold cells of a
// cascade's propagation box (lpv::propagation_box: within a cell of the scene's bounds), every
// lane of a tile counted, as it runs, masked or not; and the boxes' cells.
struct IterationCells {
    double lanes = 0.0, boxed = 0.0;
};
IterationCells iteration_cells(const lpv::Uniforms& u, uint32_t cascades) {
    IterationCells cells;
    for (uint32_t c = 0; c < cascades; ++c) {
        const glm::ivec3 first(u.cascade[c].box_min), last(u.cascade[c].box_max);
        if (glm::any(glm::lessThan(last, first))) continue;
        const glm::ivec3 size = last - first + 1;
        cells.boxed += double(size.x) * size.y * size.z;
        // Tile columns and rows, from the cascade's shifted tile grid (lpv_tile_shift).
        const glm::ivec3 shift = first % 8 / 4 * 4;
        const int columns = (last.x - shift.x) / 8 - (first.x - shift.x) / 8 + 1;
        const int rows = (last.y - shift.y) / 8 - (first.y - shift.y) / 8 + 1;
        cells.lanes += 64.0 * columns * rows * size.z;
    }
    return cells;
}

// A table's rows, each within what the engine accepts for it (lpv::validate, the GI options).
std::vector<int> parse_ints(const std::string& option, const std::string& value, uint32_t min,
                            uint32_t max) {
    std::vector<int> out;
    for (const std::string& item : samples::Cli::to_list(option, value)) {
        out.push_back(int(samples::Cli::to_uint(option, item, min, max)));
    }
    return out;
}

json summary_json(const Summary& s) {
    return {{"median_ms", s.median},
            {"mad_ms", s.mad},
            {"min_ms", s.min},
            {"max_ms", s.max},
            {"samples", s.samples}};
}

int run(const Options& o) {
    eng::vk::ContextDesc desc;
    desc.app_name = "lpv_bench";
    desc.device = o.device;
    desc.validation = o.validation;
    desc.requirements = samples::Renderer::requirements();
    eng::vk::Context context(desc);
    const eng::scene::Scene scene = samples::load_scene(o.scene);
    std::filesystem::create_directories(o.out);
    const auto start = std::chrono::steady_clock::now();
    Bench bench(o, context, scene);
    json results;
    results["device"] = {{"name", context.info().name},
                         {"driver", context.info().driver},
                         {"type", eng::vk::device_type_name(context.info().type)}};
    results["setup"] = {
        {"scene", scene.name},
        {"resolution", {o.width, o.height}},
        {"csm", fmt::format("{} cascades of {}^2", bench.base.shadows.cascades,
                            bench.base.shadows.resolution)},
        {"lpv", fmt::format("{} cascades of {}^3, RSM {}^2 per cascade, {} propagations unless "
                            "varied",
                            bench.base.lpv.cascades, bench.base.lpv.grid, bench.base.lpv.rsm_size,
                            bench.base.lpv.propagations)},
        {"warmup_frames", o.warmup},
        {"measured_frames", o.frames},
        {"quick", o.quick}};
    std::string markdown = fmt::format(
        "# LPV benchmark on {} ({})\n\nScene {}, {}x{}, {}; warm-up {} frames, "
        "median ± median absolute deviation of {} frames (the variants of a row in interleaved "
        "frames), GPU timestamps per node.\n"
        "Paper: GeForce GTX 960.\n\n",
        context.info().name, context.info().driver, scene.name, o.width, o.height,
        results["setup"]["csm"].get<std::string>(), o.warmup, o.frames);
    std::printf("device: %s (%s)\n", context.info().name.c_str(), context.info().driver.c_str());

    // The device's limits, probed before the tables and again before the roofline, the best of
    // the two kept: the roofline is what the device can do, and this VM has slow moments (one
    // run's single probe read 23.9 GFLOP/s, half its usual rate, and its roofline row 47 %).
    const auto probe = [&] {
        // 256 MiB even when quick (fewer repeats): the probe shrinks it to what the device lets
        // a shader see (maxStorageBufferRange, 128 MiB on lavapipe), and CI's quick run checks
        // that.
        return bench::probe_device(context, bench.renderer.pipelines(), 256u << 20,
                                   o.quick ? 1 : 5);
    };
    const bench::DeviceLimits first_probe = probe();

    // --- Table 1: RSM size -> RSM draw, graphics injection, compute injection ---------------
    bench::Table t1{"Table 1: RSM size vs time (ms)",
                    {"RSM", "paper draw", "paper inject GS", "paper inject CS", "RSM draw",
                     "inject graphics", "inject compute"},
                    {}};
    bench::Plot p1{
        "Table 1: RSM size vs time",
        "RSM size per cascade (texels per side)",
        "ms",
        true,
        true,
        {"RSM draw", "inject graphics", "inject compute", "paper draw", "paper GS", "paper CS"},
        {false, false, false, true, true, true},
        {}};
    json j1 = json::array();
    for (int rsm : o.rsm_sizes) {
        samples::RenderSettings s = bench.base;
        s.lpv.rsm_size = uint32_t(rsm);
        // The paper's table times an RSM of that many texels, each a VPL: rendered as it is,
        // not finer and merged (Settings::rsm_supersample).
        s.lpv.rsm_supersample = 1;
        lpv::apply_variant(s.lpv, "graphics-gather");
        s.extra_nodes = {"lpv.inject.compute"};
        auto m = bench.measure(s);
        const auto paper = std::find_if(bench::paper_table1().begin(), bench::paper_table1().end(),
                                        [&](const auto& r) { return r.rsm == rsm; });
        const bool has_paper = paper != bench::paper_table1().end();
        auto pv = [&](double v) { return has_paper ? fmt::format("{:.2f}", v) : std::string("-"); };
        const Summary draw = m["lpv.rsm"], gs = m["lpv.inject.graphics"],
                      cs = m["lpv.inject.compute"];
        t1.rows.push_back({fmt::format("{}²", rsm), pv(has_paper ? paper->draw : 0),
                           pv(has_paper ? paper->inject_gs : 0),
                           pv(has_paper ? paper->inject_cs : 0),
                           bench::fmt_ms(draw.median, draw.mad), bench::fmt_ms(gs.median, gs.mad),
                           bench::fmt_ms(cs.median, cs.mad)});
        p1.rows.push_back({double(rsm), draw.median, gs.median, cs.median,
                           has_paper ? paper->draw : NAN, has_paper ? paper->inject_gs : NAN,
                           has_paper ? paper->inject_cs : NAN});
        j1.push_back({{"rsm", rsm},
                      {"rsm_draw", summary_json(draw)},
                      {"inject_graphics", summary_json(gs)},
                      {"inject_compute", summary_json(cs)},
                      {"paper", has_paper ? json{{"draw", paper->draw},
                                                 {"inject_gs", paper->inject_gs},
                                                 {"inject_cs", paper->inject_cs}}
                                          : json()}});
        std::printf("table 1: RSM %d^2 done\n", rsm);
    }
    results["table1"] = j1;

    // --- Tables 2 and 3: propagation time per variant ------------------------------------
    auto variant_table = [&](const std::string& title, const char* key_name,
                             const std::vector<int>& keys,
                             const std::vector<bench::PaperVariantRow>& paper_rows,
                             bool vary_grid) {
        bench::Table t{title, {key_name}, {}};
        for (const auto& v : kVariants) t.header.push_back("paper " + v);
        for (const auto& v : kColumns) t.header.push_back(v);
        json j = json::array();
        std::vector<std::vector<double>> medians;
        for (int key : keys) {
            samples::RenderSettings s = bench.base;
            if (vary_grid) {
                s.lpv.grid = uint32_t(key);
            } else {
                s.lpv.propagations = uint32_t(key);
            }
            const auto paper = std::find_if(paper_rows.begin(), paper_rows.end(),
                                            [&](const auto& r) { return r.key == key; });
            std::vector<std::string> row{vary_grid ? fmt::format("{}³", key) : std::to_string(key)};
            for (const auto& v : kVariants) {
                row.push_back(paper != paper_rows.end()
                                  ? fmt::format("{:.2f}", bench::paper_value(*paper, v))
                                  : "-");
            }
            json entry{{key_name, key}};
            std::vector<double> line{double(key)};
            std::vector<samples::RenderSettings> configs;
            for (const auto& v : kColumns) {
                configure(s, v);
                configs.push_back(s);
            }
            const auto measured = bench.measure(configs);
            for (size_t vi = 0; vi < kColumns.size(); ++vi) {
                const std::string& v = kColumns[vi];
                if (!bench.unavailable[vi].empty()) {  // past a limit of this device
                    row.push_back("n/a");
                    entry[v] = json{{"unavailable", bench.unavailable[vi]}};
                    line.push_back(NAN);
                    continue;
                }
                auto m = measured[vi];
                const Summary p = m[propagation_node(v)];
                row.push_back(bench::fmt_ms(p.median, p.mad));
                entry[v] = summary_json(p);
                if (paper != paper_rows.end()) entry["paper"][v] = bench::paper_value(*paper, v);
                line.push_back(p.median);
            }
            for (const auto& v : kVariants) {
                line.push_back(paper != paper_rows.end() ? bench::paper_value(*paper, v) : NAN);
            }
            t.rows.push_back(row);
            j.push_back(entry);
            medians.push_back(line);
            std::printf("%s: %d done\n", title.c_str(), key);
        }
        return std::tuple{t, j, medians};
    };
    auto [t2, j2, m2] = variant_table("Table 2: propagations vs propagation time (ms)",
                                      "propagations", o.propagations, bench::paper_table2(), false);
    auto [t3, j3, m3] =
        variant_table(fmt::format("Table 3: LPV size vs propagation time (ms), {} propagations",
                                  kPaperPropagations),
                      "lpv", o.lpv_sizes, bench::paper_table3(), true);
    results["table2"] = j2;
    results["table3"] = j3;
    std::vector<std::string> series;
    std::vector<bool> dashed;
    for (const auto& v : kColumns) series.push_back(v), dashed.push_back(false);
    for (const auto& v : kVariants) series.push_back("paper " + v), dashed.push_back(true);
    bench::Plot p2{
        "Table 2: propagations vs time", "propagations", "ms", true, true, series, dashed, m2};
    bench::Plot p3{fmt::format("Table 3: LPV size vs time ({} propagations)", kPaperPropagations),
                   "LPV cells per axis",
                   "ms",
                   true,
                   true,
                   series,
                   dashed,
                   m3};

    // --- Derived figures ---------------------------------------------------------------
    // Per lane an iteration runs (iteration_cells: the atrium's boxes hold 6 % of its cascades'
    // cells, so dividing by all of them, as this table did before the propagation box, told the
    // cost of cells that never run).
    const uint32_t cascades = bench.base.lpv.cascades;
    std::map<int, IterationCells> run_cells;  // table 3's sizes, and the roofline's 32^3
    std::vector<int> sizes = o.lpv_sizes;
    sizes.push_back(32);
    for (int n : sizes) {
        samples::RenderSettings s = bench.base;
        s.lpv.grid = uint32_t(n);
        run_cells[n] = iteration_cells(bench.frame_uniforms(s), cascades);
    }
    bench::Table derived{
        "Derived: time per lane per iteration (ns; the lanes of the tiles that hold the "
        "propagation boxes' cells, for the slot scatter every cell) and its growth; fit of time "
        "vs iterations",
        {"variant"},
        {}};
    for (int n : o.lpv_sizes) {
        derived.header.push_back(
            fmt::format("ns/lane-iter {}³ ({:.0f} lanes)", n, run_cells[n].lanes));
    }
    derived.header.insert(derived.header.end(),
                          {"growth 16³→64³", "fit: ms fixed", "fit: ms per iteration", "fit R²"});
    json jd = json::object();
    for (int n : o.lpv_sizes) {
        jd["lanes_per_iteration"][std::to_string(n)] = run_cells[n].lanes;
        jd["cells_in_the_boxes"][std::to_string(n)] = run_cells[n].boxed;
    }
    for (size_t vi = 0; vi < kColumns.size(); ++vi) {
        const std::string& v = kColumns[vi];
        std::vector<std::string> row{v};
        std::map<int, double> per_cell;
        for (size_t k = 0; k < o.lpv_sizes.size(); ++k) {
            const double n = o.lpv_sizes[k];
            const double lanes =
                pass_model(v).every_cell ? n * n * n * cascades : run_cells[o.lpv_sizes[k]].lanes;
            const double ns = m3[k][vi + 1] * 1e6 / (lanes * kPaperPropagations);
            per_cell[o.lpv_sizes[k]] = ns;
            row.push_back(std::isnan(ns) ? "n/a" : fmt::format("{:.1f}", ns));
            jd[v]["ns_per_lane_iteration"][std::to_string(o.lpv_sizes[k])] = ns;
        }
        const bool growth_known = per_cell.count(16) && per_cell.count(64);
        const double growth = growth_known ? per_cell[64] / per_cell[16] : NAN;
        row.push_back(growth_known && !std::isnan(growth) ? fmt::format("{:.2f}x", growth) : "-");
        // Least squares t = a + b k over table 2.
        double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
        const double n = double(m2.size());
        for (const auto& line : m2) {
            const double x = line[0], y = line[vi + 1];
            sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y;
        }
        const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
        const double r = (n * sxy - sx * sy) / std::sqrt((n * sxx - sx * sx) * (n * syy - sy * sy));
        row.push_back(fmt::format("{:.2f}", a));
        row.push_back(fmt::format("{:.3f}", b));
        row.push_back(fmt::format("{:.4f}", r * r));
        jd[v]["growth_16_to_64"] = growth_known ? json(growth) : json();
        jd[v]["fit"] = {{"fixed_ms", a}, {"ms_per_iteration", b}, {"r2", r * r}};
        derived.rows.push_back(row);
    }
    results["derived"] = jd;

    // --- Roofline -------------------------------------------------------------------------
    // The lanes a fully lit iteration runs at 32^3 (iteration_cells; the atrium's boxes hold 6 %
    // of its cascades' cells, their tiles 10 %). Before the box, every cell of the cascades
    // (32^3 x 4), which is what an iteration ran once the light had filled them.
    const IterationCells at32 = run_cells.at(32);
    const double cells32 = at32.lanes, boxed32 = at32.boxed;
    const bench::DeviceLimits second_probe = probe();
    bench::DeviceLimits limits = second_probe;
    limits.compute_copy_gbps = std::max(first_probe.compute_copy_gbps, limits.compute_copy_gbps);
    limits.transfer_copy_gbps = std::max(first_probe.transfer_copy_gbps, limits.transfer_copy_gbps);
    limits.alu_gflops = std::max(first_probe.alu_gflops, limits.alu_gflops);
    bench::Table roof{
        fmt::format(
            "Roofline: compute copy {:.1f} GB/s, transfer copy {:.1f} GB/s, FMA {:.1f} GFLOP/s",
            limits.compute_copy_gbps, limits.transfer_copy_gbps, limits.alu_gflops),
        {"variant", "bytes/cell-iter (min)", "flops/cell-iter", "bound",
         fmt::format("roofline ms/iter ({:.0f} lanes: the boxes' tiles; the slots every cell)",
                     cells32),
         "measured ms/iter", "achieved"},
        {}};
    json jr{{"cells_run_per_iteration", cells32},
            {"cells_in_the_boxes", boxed32},
            {"compute_copy_gbps", limits.compute_copy_gbps},
            {"transfer_copy_gbps", limits.transfer_copy_gbps},
            {"alu_gflops", limits.alu_gflops},
            {"probe_bytes", limits.bytes},
            {"probes",
             {{{"compute_copy_gbps", first_probe.compute_copy_gbps},
               {"transfer_copy_gbps", first_probe.transfer_copy_gbps},
               {"alu_gflops", first_probe.alu_gflops}},
              {{"compute_copy_gbps", second_probe.compute_copy_gbps},
               {"transfer_copy_gbps", second_probe.transfer_copy_gbps},
               {"alu_gflops", second_probe.alu_gflops}}}}};
    for (size_t vi = 0; vi < kColumns.size(); ++vi) {
        const auto model = pass_model(kColumns[vi]);
        // The best bandwidth either copy reached is what the memory system can do.
        const double bandwidth = std::max(limits.compute_copy_gbps, limits.transfer_copy_gbps);
        const double lanes = model.every_cell ? 32.0 * 32.0 * 32.0 * cascades : cells32;
        const double t_mem = model.bytes * lanes / (bandwidth * 1e9) * 1e3;
        const double t_alu = model.flops * lanes / (limits.alu_gflops * 1e9) * 1e3;
        const double roofline = std::max(t_mem, t_alu);
        // Measured per iteration: the slope of the fit over table 2 (fixed costs excluded).
        const double measured = jd[kColumns[vi]]["fit"]["ms_per_iteration"].get<double>();
        const double fraction = measured > 0 ? roofline / measured : NAN;
        roof.rows.push_back(
            {kColumns[vi], fmt::format("{:.0f}", model.bytes), fmt::format("{:.0f}", model.flops),
             t_mem > t_alu ? "memory" : "arithmetic", fmt::format("{:.3f}", roofline),
             fmt::format("{:.3f}", measured), fmt::format("{:.1f} %", 100.0 * fraction)});
        jr["variants"][kColumns[vi]] = {{"bytes_per_cell_iteration", model.bytes},
                                        {"bytes_model", model.note},
                                        {"flops_per_cell_iteration", model.flops},
                                        {"roofline_ms_per_iteration", roofline},
                                        {"memory_bound_ms", t_mem},
                                        {"arithmetic_bound_ms", t_alu},
                                        {"measured_ms_per_iteration", measured},
                                        {"achieved_fraction", fraction}};
    }
    results["roofline"] = jr;

    // --- GI updated only when needed: a camera-only frame against one that rebuilds --------
    // Renderers in interleaved frames, in pairs that see the same frames: one that rebuilds the
    // volumes every frame and one with Settings::reuse on whose camera moves a millimetre a frame
    // (within a cell); then the same two with a camera that walks a finest cell a frame (reuse
    // builds the cascades that moved and keeps the others).
    bench::Table reuse_table{"GI updated only when needed: whole GPU frame (ms)",
                             {"frame", "ms", "GI nodes run", "cascades built", "vs rebuilt"},
                             {}};
    {
        samples::Renderer reusing(context, scene), walking(context, scene),
            walking_rebuilt(context, scene);
        bench.renderer.settings = walking_rebuilt.settings = bench.base;
        reusing.settings = walking.settings = bench.base;
        reusing.settings.lpv.reuse = walking.settings.lpv.reuse = true;
        eng::scene::Camera camera =
            scene.cameras.empty() ? eng::scene::default_camera(scene.bounds()) : scene.cameras[0];
        // Along the scene's longer horizontal side. Cascades clamped to a scene smaller than
        // they are do not move at all (the atrium: its finest cascade covers it).
        eng::scene::Camera walker = camera;
        const glm::vec3 extent = scene.bounds().size();
        const glm::vec3 walk = extent.x >= extent.z ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
        const eng::scene::DirectionalLight sun =
            scene.lights.empty() ? eng::scene::DirectionalLight{} : scene.lights[0];
        samples::TimingStats rebuilt, camera_only, walked, walked_rebuilt;
        size_t rebuilt_nodes = 0, reused_nodes = 0, walking_nodes = 0, walking_built = 0;
        const auto total = [](const samples::Renderer& r, size_t& gi_nodes) {
            double ms = 0;
            gi_nodes = 0;
            for (const auto& t : r.timings()) {
                ms += t.ms;
                if (t.name.starts_with("lpv.")) ++gi_nodes;
            }
            return ms;
        };
        for (uint32_t f = 0; f < o.warmup + o.frames; ++f) {
            bench.renderer.render(camera, sun);
            camera.position.x += 1e-3f;
            reusing.render(camera, sun);
            walking_rebuilt.render(walker, sun);
            walking.render(walker, sun);
            walker.position += walk * walking.lpv().cascades().at(0).cell_size;
            if (f < o.warmup) continue;
            rebuilt.add_frame(total(bench.renderer, rebuilt_nodes));
            camera_only.add_frame(total(reusing, reused_nodes));
            size_t unused = 0;
            walked_rebuilt.add_frame(total(walking_rebuilt, unused));
            walked.add_frame(total(walking, walking_nodes));
            walking_built += walking.lpv().last_frame_built().size();
            if (!reusing.lpv().last_frame_reused()) {
                eng::fail("the camera-only frame {} rebuilt its volumes", f);
            }
        }
        const double a = rebuilt.frame().median, b = camera_only.frame().median,
                     c = walked_rebuilt.frame().median, d = walked.frame().median;
        const std::string all = std::to_string(bench.base.lpv.cascades);
        const double built_per_frame = double(walking_built) / double(o.frames);
        reuse_table.rows = {
            {"still camera, rebuilt every frame (reuse off)", fmt::format("{:.1f}", a),
             std::to_string(rebuilt_nodes), all, "1"},
            {"camera-only frame (reuse on)", fmt::format("{:.1f}", b), std::to_string(reused_nodes),
             "0", fmt::format("{:.2f}x", b / a)},
            {"camera walking a finest cell a frame, rebuilt every frame (reuse off)",
             fmt::format("{:.1f}", c), std::to_string(rebuilt_nodes), all, "1"},
            {"the same walk (reuse on)", fmt::format("{:.1f}", d), std::to_string(walking_nodes),
             fmt::format("{:.2f} (mean)", built_per_frame), fmt::format("{:.2f}x", d / c)}};
        results["reuse"] = json{{"rebuilt_ms", a},
                                {"camera_only_ms", b},
                                {"walking_rebuilt_ms", c},
                                {"walking_ms", d},
                                {"walking_cascades_built_per_frame", built_per_frame}};
    }

    // --- Extensions: what each costs when on -----------------------------------------------
    // Renderers with and without the extension in interleaved frames, both building the GI
    // every frame (reuse off): the GI nodes' time, and the extension's own nodes.
    bench::Table extensions{"Extensions: GI nodes per frame, built every frame (ms)",
                            {"extension", "off", "on", "its own nodes", "on / off"},
                            {}};
    struct Extension {
        const char* name;
        std::function<void(samples::RenderSettings&)> on;
        std::vector<std::string> nodes;  // its own (names, or the start of their names)
        const char* key;
    };
    const std::vector<Extension> extension_list{
        {"sky light (--sky-light on)",
         [](samples::RenderSettings& r) { r.lpv.sky_light = true; },
         {"lpv.sky.depth", "lpv.sky"},
         "sky_light"},
        {"fog (--fog 0.03)",
         [](samples::RenderSettings& r) { r.lpv.fog = 0.03f; },
         {"lpv.fog"},  // lpv.fog.source and lpv.fog
         "fog"},
        {"glossy reflections (--glossy on)",
         [](samples::RenderSettings& r) { r.lpv.glossy = true; },
         {"lpv.glossy"},
         "glossy"},
        // No node of its own: a target more in lpv.rsm, a second VPL per texel in the injection.
        {"two bounces (--bounces 2)",
         [](samples::RenderSettings& r) { r.lpv.bounces = 2; },
         {"lpv.bounce2"},
         "bounces"},
        {"translucency (--translucency on)",
         [](samples::RenderSettings& r) { r.lpv.translucency = true; },
         {},
         "translucency"},
        // No node of its own either: the propagation node's time with it (the default step's in
        // the off column's GI).
        {"direction-preserving propagation (--propagation direction-preserving)",
         [](samples::RenderSettings& r) {
             r.lpv.propagation = lpv::Propagation::DirectionPreserving;
         },
         {"lpv.propagate"},
         "direction_preserving"}};
    for (const Extension& x : extension_list) {
        samples::Renderer off(context, scene), on(context, scene);
        off.settings = on.settings = bench.base;
        x.on(on.settings);
        const eng::scene::Camera camera =
            scene.cameras.empty() ? eng::scene::default_camera(scene.bounds()) : scene.cameras[0];
        const eng::scene::DirectionalLight sun =
            scene.lights.empty() ? eng::scene::DirectionalLight{} : scene.lights[0];
        samples::TimingStats gi_off, gi_on, own;
        const auto gi_ms = [](const samples::Renderer& r) {
            double ms = 0;
            for (const auto& t : r.timings()) {
                if (t.name.starts_with("lpv.")) ms += t.ms;
            }
            return ms;
        };
        const auto own_ms = [&](const samples::Renderer& r) {
            double ms = 0;
            for (const auto& t : r.timings()) {
                if (std::any_of(x.nodes.begin(), x.nodes.end(),
                                [&](const std::string& n) { return t.name.starts_with(n); })) {
                    ms += t.ms;
                }
            }
            return ms;
        };
        for (uint32_t f = 0; f < o.warmup + o.frames; ++f) {
            off.render(camera, sun);
            on.render(camera, sun);
            if (f < o.warmup) continue;
            gi_off.add_frame(gi_ms(off));
            gi_on.add_frame(gi_ms(on));
            own.add_frame(own_ms(on));
        }
        const double a = gi_off.frame().median, b = gi_on.frame().median;
        std::string names;
        for (const auto& n : x.nodes) names += (names.empty() ? "" : ", ") + n;
        extensions.rows.push_back({x.name, fmt::format("{:.1f}", a), fmt::format("{:.1f}", b),
                                   names.empty()
                                       ? std::string("none (in lpv.rsm and the injection)")
                                       : fmt::format("{:.1f} ({})", own.frame().median, names),
                                   fmt::format("{:.2f}x", b / a)});
        results["extensions"][x.key] =
            json{{"gi_off_ms", a}, {"gi_on_ms", b}, {"own_nodes_ms", own.frame().median}};
    }

    // --- Figures 3 and 4 ----------------------------------------------------------------------
    auto frame = [&](samples::RenderSettings s) {
        bench.renderer.settings = s;
        const auto& camera =
            scene.cameras.empty() ? eng::scene::default_camera(scene.bounds()) : scene.cameras[0];
        bench.renderer.render(
            camera, scene.lights.empty() ? eng::scene::DirectionalLight{} : scene.lights[0],
            {"ldr"});
        return bench.renderer.layer("ldr");
    };
    std::vector<bench::Panel> fig3;
    {
        samples::RenderSettings s = bench.base;
        s.gi = false;
        fig3.push_back({"direct light only", frame(s)});
        for (int k : o.figure_propagations) {
            s = bench.base;
            s.lpv.propagations = uint32_t(k);
            fig3.push_back({fmt::format("GI, {} propagations", k), frame(s)});
        }
    }
    std::vector<bench::Panel> fig4;
    for (const auto& v : kVariants) {
        samples::RenderSettings s = bench.base;
        lpv::apply_variant(s.lpv, v);
        fig4.push_back({v, frame(s)});
    }
    eng::img::write_png(o.out / "figure3.png", bench::montage(fig3, 2));
    eng::img::write_png(o.out / "figure4.png", bench::montage(fig4, 2));

    // --- Output -----------------------------------------------------------------------------
    markdown += t1.markdown() + "\n" + t2.markdown() + "\n" + t3.markdown() + "\n" +
                derived.markdown() + "\n" + roof.markdown() + "\n" + reuse_table.markdown() + "\n" +
                extensions.markdown() + "\n";
    std::fputs(("\n" + markdown).c_str(), stdout);
    bench::write_text(o.out / "tables.md", markdown);
    bench::write_text(o.out / "table1.csv", t1.csv());
    bench::write_text(o.out / "table2.csv", t2.csv());
    bench::write_text(o.out / "table3.csv", t3.csv());
    bench::write_text(o.out / "derived.csv", derived.csv());
    bench::write_text(o.out / "roofline.csv", roof.csv());
    bench::write_text(o.out / "table1.json", j1.dump(2));
    bench::write_text(o.out / "table2.json", j2.dump(2));
    bench::write_text(o.out / "table3.json", j3.dump(2));
    results["seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bench::write_text(o.out / "results.json", results.dump(2));
    bool plots = bench::plot(o.out / "table1", p1);
    plots = bench::plot(o.out / "table2", p2) && plots;
    plots = bench::plot(o.out / "table3", p3) && plots;
    std::printf(
        "\nwritten to %s: tables.md, table{1,2,3}.{csv,json}, derived.csv, roofline.csv, "
        "results.json, "
        "figure3.png, figure4.png%s (%.0f s)\n",
        o.out.string().c_str(), plots ? ", table{1,2,3}.png" : " (plots failed)",
        results["seconds"].get<double>());
    if (context.validation_enabled() && context.validation().errors() > 0) return 3;
    return plots ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Options o;
        samples::Cli cli(
            "lpv_bench",
            "Reproduces the paper's tables 1-3 (RSM size, propagation count and LPV size against "
            "GPU\n"
            "time) and figures 3-4 on this device, with derived per-cell costs and a roofline.");
        cli.flag("--quick",
                 "small sizes and few frames: well under a minute on lavapipe (CI smoke test)",
                 [&] {
                     o.quick = true;
                     o.warmup = 1;
                     o.frames = 2;
                     o.width = 256;
                     o.height = 144;
                     o.rsm_sizes = {32, 64};
                     o.propagations = {1, 2};
                     o.lpv_sizes = {8, 16};
                     o.figure_propagations = {2, 8};
                 });
        cli.option("--out", "FOLDER", "output folder [out/bench]",
                   [&](const std::string& v) { o.out = v; });
        cli.option("--warmup", "N", "frames before measuring [2]", [&](const std::string& v) {
            o.warmup = samples::Cli::to_uint("--warmup", v, 0, 1000);
        });
        cli.option("--frames", "N", "measured frames per configuration [7]",
                   [&](const std::string& v) {
                       o.frames = samples::Cli::to_uint("--frames", v, 1, 10000);
                   });
        cli.option("--width", "PIXELS", "render width [1280]", [&](const std::string& v) {
            o.width = samples::Cli::to_uint("--width", v, 16, 8192);
        });
        cli.option("--height", "PIXELS", "render height [720]", [&](const std::string& v) {
            o.height = samples::Cli::to_uint("--height", v, 16, 8192);
        });
        cli.option("--scene", "NAME|FILE", "scene [atrium]",
                   [&](const std::string& v) { o.scene = v; });
        cli.option(
            "--rsm-sizes", "LIST", "table 1 rows [32,64,128,256,512]",
            [&](const std::string& v) { o.rsm_sizes = parse_ints("--rsm-sizes", v, 4, 2048); });
        cli.option("--propagations", "LIST", "table 2 rows [1,2,4,8,16,32]",
                   [&](const std::string& v) {
                       o.propagations = parse_ints("--propagations", v, 0, 256);
                   });
        cli.option("--lpv-sizes", "LIST", "table 3 rows [8,16,32,64]", [&](const std::string& v) {
            o.lpv_sizes = parse_ints("--lpv-sizes", v, 4, 128);
        });
        cli.option("--device", "NAME", "device whose name contains NAME",
                   [&](const std::string& v) { o.device = v; });
        cli.flag("--validation", "run under the Vulkan validation layers",
                 [&] { o.validation = true; });
        if (!cli.parse(argc, argv)) return 0;
        samples::prepare_folder(o.out, "--out");  // before the device and minutes of frames
        return run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lpv_bench: error: %s\n", e.what());
        return 1;
    }
}
