#pragma once
// The Boykov-Kolmogorov max-flow graph (libmaxflow) of the graph cut and the
// boundary refinement, and how their flows run.
#include <cstdint>
#include <memory>
#include <vector>

#include <maxflow/graph.h>

#include "util/Progress.h"

namespace hepatica {

using FlowGraph = maxflow::Graph<float, float, float>;

/// The flow of one graph and which nodes end on the source (liver) side.
struct FlowResult {
  double flow = 0.0;
  std::vector<uint8_t> source;
};

FlowResult solveFlow(FlowGraph& graph, int nodes);

/// libmaxflow's max-flow has no callback and runs for seconds on a CT's
/// graph: here Cancel returns at once (runAbandonable) and the flow ends on
/// its own thread, which owns the graph and frees it.
FlowResult solveFlowAbandonable(std::shared_ptr<FlowGraph> graph, int nodes, const Progress& progress);

/// A new graph's arc array (`arcs` arcs, 2 per edge) is still untouched: let
/// its first touch use huge pages (> 100 MB on a CT).
void adviseArcHugePages(FlowGraph& graph, size_t arcs);

} // namespace hepatica
