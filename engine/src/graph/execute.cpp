#include "engine/graph/backend.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"

namespace eng::rg {

void execute(const CompiledGraph& graph, GraphBackend& backend) {
    backend.begin_graph(graph);
    for (uint32_t n : graph.order) {
        const NodeDecl& node = graph.graph->node(n);
        backend.begin_node(graph, n);
        NodeContext ctx(graph, n, backend);
        try {
            if (!node.multi_pass) {
                ctx.begin_pass(0);
                node.execute(ctx);
                ctx.end_pass();
            } else {
                node.execute(ctx);
                if (ctx.passes_recorded() != node.pass_count) {
                    fail(
                        "multi-pass node '{}' recorded {} of its {} passes; its execute must "
                        "call begin_pass(i)/end_pass() for every pass in order",
                        node.name, ctx.passes_recorded(), node.pass_count);
                }
            }
        } catch (...) {
            // Leave the command buffer as a node boundary would (no rendering open, the node's
            // label closed), so that the caller's error handling can end and drop it.
            ctx.abandon_pass();
            backend.end_node(graph, n);
            throw;
        }
        backend.end_node(graph, n);
    }
    backend.barriers(graph, graph.final_barriers);
    backend.end_graph(graph);
}

}  // namespace eng::rg
