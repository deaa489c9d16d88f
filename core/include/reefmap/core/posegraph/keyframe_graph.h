#pragma once
// Keyframes and the pose-graph edges between them; the local map is a breadth-first search over
// this graph from the current keyframe (thesis §4.3.1, Wang et al. 2019), optionally joined by the
// keyframes whose cameras are near the current one.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/surfel/surfel.h"

namespace reefmap {

struct Keyframe {
  std::size_t frame_index = 0;         // Frame::index of the frame that became this keyframe
  double stamp = 0.0;                  // seconds
  SE3d T_W_K = SE3d::Identity();       // current estimate (moved by pose-graph optimisation)
  SE3d T_W_K_odom = SE3d::Identity();  // pose as received from the (possibly drifting) source
  std::optional<SE3d> T_W_K_gt;        // exact pose when the sequence provides one
};

enum class EdgeType : std::uint8_t { kSequential, kLoop };

// Relative-pose constraint: the pose of keyframe `to` seen from keyframe `from`.
struct PoseGraphEdge {
  KeyframeId from = kNoKeyframe;
  KeyframeId to = kNoKeyframe;
  SE3d T_from_to = SE3d::Identity();  // measured T_Kfrom_Kto
  EdgeType type = EdgeType::kSequential;
  double translation_sigma_m = 0.01;  // standard deviation of each translation component
  double rotation_sigma_rad = 0.01;   // standard deviation of each rotation-vector component
};

class KeyframeGraph {
 public:
  // Appends a keyframe; ids are dense, starting at 0.
  KeyframeId AddKeyframe(const Keyframe& keyframe);
  // Adds an undirected adjacency for the BFS and the constraint for the optimiser. Both ends must
  // exist and differ.
  void AddEdge(const PoseGraphEdge& edge);

  std::size_t size() const { return keyframes_.size(); }
  bool empty() const { return keyframes_.empty(); }
  const Keyframe& operator[](KeyframeId id) const { return keyframes_[id]; }
  Keyframe& operator[](KeyframeId id) { return keyframes_[id]; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  const std::vector<KeyframeId>& neighbours(KeyframeId id) const { return adjacency_[id]; }
  std::size_t num_loop_edges() const { return num_loop_edges_; }

  // Keyframes reachable from `start` in at most max_hops edges, in BFS order (start first).
  // Cost O(keyframes and edges visited), independent of the graph size.
  std::vector<KeyframeId> LocalMap(KeyframeId start, int max_hops) const;
  // The same, followed (in id order) by every other keyframe whose estimated camera centre lies
  // within radius_m of start's: the views of a survey's neighbouring lane, which are many hops
  // away in the graph until a loop closure links them. radius_m = 0 gives LocalMap(start,
  // max_hops). Cost O(keyframes) for the distance scan, a few ns each.
  std::vector<KeyframeId> LocalMap(KeyframeId start, int max_hops, double radius_m) const;

 private:
  std::vector<Keyframe> keyframes_;
  std::vector<PoseGraphEdge> edges_;
  std::vector<std::vector<KeyframeId>> adjacency_;
  std::size_t num_loop_edges_ = 0;
  // BFS scratch: visited_[k] == generation_ marks k as visited in the current search.
  mutable std::vector<std::uint32_t> visited_;
  mutable std::uint32_t generation_ = 0;
};

}  // namespace reefmap
