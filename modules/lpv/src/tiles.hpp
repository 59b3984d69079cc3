#pragma once
// Internal to the LPV module: the active tiles of a propagation node (shaders/include/lpv/
// tiles.glsl), shared by the compute and the graphics propagators. Before each iteration a tile
// pass lists the tiles that have work; the iteration then runs over the list only, as an
// indirect dispatch of one workgroup per tile (compute) or an indirect draw of one instance per
// tile (graphics). The tile pass is a compute dispatch in either node: in a graphics node it is a
// pass without attachments, recorded outside rendering (NodeDecl::pass_kind).
#include <string>
#include <vector>

#include "engine/graph/node_context.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

// How an iteration runs over its list: its arguments per iteration are
//   Dispatch: (LPV_TILE_ROW, rows, 1, list length), a VkDispatchIndirectCommand and the length;
//   Draw:     (vertices per tile, list length, 0, 0), a VkDrawIndirectCommand of one instance per
//             listed tile, in index order (the tile pass's ".draw" builds, one workgroup).
enum class TileRun { Dispatch, Draw };

// The flags (one per 8x8x1 tile and layer; layer 0 the injected volume's, set by the seed pass),
// the per-iteration arguments and the list, as each pass declared them. A node declares and
// records, in passes of their own and in this order: the reset, the seed, then per iteration
// the tile pass and its run.
class TileList {
public:
    TileList() = default;
    // `vertices`: what one tile draws (Draw only).
    TileList(uint32_t n, uint32_t cascades, uint32_t k_count, TileRun run = TileRun::Dispatch,
             uint32_t vertices = 0)
        : tiles_(((n + 7) / 8) * cascades * ((n + 7) / 8) * n)  // lpv_tile_grid
        , iterations_(k_count)
        , run_(run)
        , vertices_(vertices) {}

    uint32_t tiles() const { return tiles_; }

    // The pass that resets the flags and arguments (a transfer: a pass without attachments).
    void declare_reset(eng::rg::RenderGraph& graph, eng::rg::NodeBuilder& pass, const Frame& f,
                       const std::string& prefix);
    // The pass that flags the tiles holding injected light (tiles_seed.comp): the first
    // iteration's sources. It reads the injected R, G and B volumes as storage images.
    void declare_seed(eng::rg::NodeBuilder& pass, const Volume& injected);
    // Iteration k's tile pass, then its propagation pass (which sets the flags of layer k + 1;
    // `stages`: those of the shaders that read the list and write the flags, 0 for the node
    // kind's default).
    void declare_list(eng::rg::NodeBuilder& pass);
    void declare_run(eng::rg::NodeBuilder& pass, VkPipelineStageFlags2 list_stages = 0,
                     VkPipelineStageFlags2 flag_stages = 0);

    void record_reset(eng::rg::NodeContext& ctx) const;
    void record_seed(eng::rg::NodeContext& ctx, eng::rg::UniformSlice uniforms,
                     const Frame& f) const;
    // Binds and dispatches the tile pass's shader for iteration k.
    void record_list(eng::rg::NodeContext& ctx, eng::rg::UniformSlice uniforms,
                     const std::string& shader, uint32_t k) const;
    // Runs iteration k over its list with the bound pipeline.
    void run(eng::rg::NodeContext& ctx, uint32_t k) const;

    // What iteration k's propagation pass binds.
    eng::rg::BufferHandle flags(uint32_t k) const { return run_lit_.at(k); }
    eng::rg::BufferHandle list(uint32_t k) const { return run_list_.at(k); }
    eng::rg::BufferHandle args(uint32_t k) const { return run_args_.at(k); }

private:
    VkDeviceSize layer_bytes() const { return VkDeviceSize(tiles_) * sizeof(uint32_t); }
    VkDeviceSize args_bytes() const { return VkDeviceSize(iterations_) * 4 * sizeof(uint32_t); }

    uint32_t tiles_ = 0, iterations_ = 0;
    TileRun run_ = TileRun::Dispatch;
    uint32_t vertices_ = 0;
    eng::rg::BufferHandle reset_lit_, reset_args_;  // the reset pass
    eng::rg::BufferHandle seed_lit_;                // the seed pass
    eng::rg::ImageHandle seed_injected_[3];
    std::vector<eng::rg::BufferHandle> list_lit_, list_args_, list_;    // per iteration: tile pass
    std::vector<eng::rg::BufferHandle> run_lit_, run_args_, run_list_;  // per iteration: its run
    eng::rg::BufferHandle lit_, args_, current_;                        // the latest versions
};

}  // namespace lpv
