#include "tiles.hpp"

namespace lpv {

using eng::rg::Usage;

namespace {

// Workgroups per row of an iteration's indirect dispatch (LPV_TILE_ROW in tiles.glsl).
constexpr uint32_t kTileRow = 8;

}  // namespace

void TileList::declare_reset(eng::rg::RenderGraph& graph, eng::rg::NodeBuilder& pass,
                             const Frame& f, const std::string& prefix) {
    lit_ = reset_lit_ = pass.write(
        graph.create_buffer(f.names(prefix + ".lit"), {layer_bytes() * (iterations_ + 1)}),
        Usage::TransferDst);
    args_ = reset_args_ = pass.write(
        graph.create_buffer(f.names(prefix + (run_ == TileRun::Draw ? ".draw" : ".dispatch")),
                            {args_bytes()}),
        Usage::TransferDst);
    // Room for the last row's spare workgroups (LPV_TILE_ROW in tiles.glsl).
    current_ = graph.create_buffer(f.names(prefix + ".tiles"),
                                   {layer_bytes() + kTileRow * sizeof(uint32_t)});
}

void TileList::declare_seed(eng::rg::NodeBuilder& pass, const Volume& injected) {
    for (int i = 0; i < 3; ++i) seed_injected_[i] = pass.read(injected.c[i], Usage::StorageRead);
    seed_lit_ = lit_ = pass.modify(lit_, Usage::StorageReadWrite);
}

void TileList::declare_list(eng::rg::NodeBuilder& pass) {
    list_lit_.push_back(pass.read(lit_, Usage::StorageRead));
    list_args_.push_back(args_ = pass.modify(args_, Usage::Atomic));
    list_.push_back(current_ = pass.write(current_, Usage::StorageWrite));
}

void TileList::declare_run(eng::rg::NodeBuilder& pass, VkPipelineStageFlags2 list_stages,
                           VkPipelineStageFlags2 flag_stages) {
    run_lit_.push_back(lit_ = pass.modify(lit_, Usage::StorageReadWrite, flag_stages));
    run_args_.push_back(pass.read(args_, Usage::IndirectBuffer));
    if (run_ == TileRun::Dispatch) pass.read(args_, Usage::StorageRead);  // the list's length
    run_list_.push_back(pass.read(current_, Usage::StorageRead, list_stages));
}

void TileList::record_reset(eng::rg::NodeContext& ctx) const {
    // Layer 0 is the seed's.
    vkCmdFillBuffer(ctx.cmd(), ctx.buffer(reset_lit_), layer_bytes(), layer_bytes() * iterations_,
                    0u);
    // Per iteration an empty list: no rows of workgroups, or no instances.
    std::vector<uint32_t> words;
    for (uint32_t k = 0; k < iterations_; ++k) {
        if (run_ == TileRun::Dispatch) {
            words.insert(words.end(), {kTileRow, 0, 1, 0});
        } else {
            words.insert(words.end(), {vertices_, 0, 0, 0});
        }
    }
    vkCmdUpdateBuffer(ctx.cmd(), ctx.buffer(reset_args_), 0, args_bytes(), words.data());
}

void TileList::record_seed(eng::rg::NodeContext& ctx, eng::rg::UniformSlice uniforms,
                           const Frame& f) const {
    ctx.bind(ctx.compute_pipeline(std::string("lpv/tiles_seed.") + f.format_suffix() + ".comp"),
             {{0, uniforms},
              {1, seed_injected_[0]},
              {2, seed_injected_[1]},
              {3, seed_injected_[2]},
              {4, seed_lit_}});
    ctx.dispatch_threads(tiles_);
}

void TileList::record_list(eng::rg::NodeContext& ctx, eng::rg::UniformSlice uniforms,
                           const std::string& shader, uint32_t k) const {
    ctx.bind(ctx.compute_pipeline(shader),
             {{0, uniforms}, {1, list_lit_[k]}, {2, list_args_[k]}, {3, list_[k]}});
    ctx.push(k);
    if (run_ == TileRun::Dispatch) {
        ctx.dispatch_threads(tiles_);
    } else {
        ctx.dispatch(1);  // one workgroup lists them in order (propagate_tiles.comp)
    }
}

void TileList::run(eng::rg::NodeContext& ctx, uint32_t k) const {
    const VkDeviceSize offset = VkDeviceSize(k) * 4 * sizeof(uint32_t);
    if (run_ == TileRun::Dispatch) {
        ctx.dispatch_indirect(run_args_[k], offset);
    } else {
        ctx.draw_indirect(run_args_[k], offset);
    }
}

}  // namespace lpv
