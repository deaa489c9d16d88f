#include "reefmap/core/posegraph/keyframe_graph.h"

#include <algorithm>
#include <cassert>

namespace reefmap {

KeyframeId KeyframeGraph::AddKeyframe(const Keyframe& keyframe) {
  keyframes_.push_back(keyframe);
  adjacency_.emplace_back();
  visited_.push_back(0);
  return static_cast<KeyframeId>(keyframes_.size() - 1);
}

void KeyframeGraph::AddEdge(const PoseGraphEdge& edge) {
  assert(edge.from < keyframes_.size() && edge.to < keyframes_.size() && edge.from != edge.to);
  edges_.push_back(edge);
  if (edge.type == EdgeType::kLoop) ++num_loop_edges_;
  auto link = [&](KeyframeId a, KeyframeId b) {
    auto& adj = adjacency_[a];
    if (std::find(adj.begin(), adj.end(), b) == adj.end()) adj.push_back(b);
  };
  link(edge.from, edge.to);
  link(edge.to, edge.from);
}

std::vector<KeyframeId> KeyframeGraph::LocalMap(KeyframeId start, int max_hops) const {
  std::vector<KeyframeId> order;
  if (start >= keyframes_.size()) return order;
  if (++generation_ == 0) {  // wrapped: reset the marks once every 2³² searches
    std::fill(visited_.begin(), visited_.end(), 0);
    generation_ = 1;
  }
  order.push_back(start);
  visited_[start] = generation_;
  std::size_t level_begin = 0;
  for (int hop = 0; hop < max_hops && level_begin < order.size(); ++hop) {
    const std::size_t level_end = order.size();
    for (std::size_t i = level_begin; i < level_end; ++i) {
      for (KeyframeId n : adjacency_[order[i]]) {
        if (visited_[n] == generation_) continue;
        visited_[n] = generation_;
        order.push_back(n);
      }
    }
    level_begin = level_end;
  }
  return order;
}

std::vector<KeyframeId> KeyframeGraph::LocalMap(KeyframeId start, int max_hops,
                                                double radius_m) const {
  std::vector<KeyframeId> order = LocalMap(start, max_hops);  // marks its keyframes visited
  if (order.empty() || !(radius_m > 0.0)) return order;
  const Eigen::Vector3d centre = keyframes_[start].T_W_K.translation();
  const double radius2 = radius_m * radius_m;
  for (KeyframeId k = 0; k < keyframes_.size(); ++k) {
    if (visited_[k] == generation_) continue;
    if ((keyframes_[k].T_W_K.translation() - centre).squaredNorm() <= radius2) order.push_back(k);
  }
  return order;
}

}  // namespace reefmap
