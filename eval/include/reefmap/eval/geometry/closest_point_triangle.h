#pragma once
// Exact closest point on a triangle to a point (Ericson, Real-Time Collision Detection §5.1.5).

#include <Eigen/Core>

namespace reefmap {

// Closest point of the (possibly degenerate) triangle abc to p, by Voronoi regions of the
// vertices, edges and face; double precision so that distances of a few micrometres survive.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

inline double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (ClosestPointOnTriangle(p, a, b, c) - p).norm();
}

}  // namespace reefmap
