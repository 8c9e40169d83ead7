#include "segmentation/FlowGraph.h"

#include "util/AbandonableWork.h"
#include "util/HugePageAllocator.h"

namespace hepatica {

FlowResult solveFlow(FlowGraph& graph, int nodes) {
  FlowResult r;
  r.flow = graph.maxflow();
  r.source.resize(size_t(nodes));
  for (int n = 0; n < nodes; ++n) r.source[size_t(n)] = graph.what_segment(n) == FlowGraph::SOURCE;
  return r;
}

FlowResult solveFlowAbandonable(std::shared_ptr<FlowGraph> graph, int nodes, const Progress& progress) {
  auto result = std::make_shared<FlowResult>();
  runAbandonable([graph = std::move(graph), result, nodes] { *result = solveFlow(*graph, nodes); }, progress);
  return std::move(*result);
}

void adviseArcHugePages(FlowGraph& graph, size_t arcs) {
  FlowGraph::arc_id first = graph.get_first_arc();
  const size_t arcBytes = size_t(reinterpret_cast<char*>(graph.get_next_arc(first)) - reinterpret_cast<char*>(first));
  adviseHugePages(first, arcs * arcBytes);
}

} // namespace hepatica
