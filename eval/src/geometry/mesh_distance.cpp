#include "reefmap/eval/geometry/mesh_distance.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <embree3/rtcore.h>

#include "reefmap/eval/geometry/closest_point_triangle.h"

namespace reefmap {

namespace {

struct MeshData {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

}  // namespace

struct MeshDistanceQuery::Impl {
  MeshData mesh;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

struct QueryState {
  const MeshData* mesh;
  Eigen::Vector3d p;
  ClosestSurfacePoint* best;
};

// Embree calls this for every triangle whose bounds intersect the current query sphere.
bool ClosestPointCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<QueryState*>(args->userPtr);
  const auto& tri = state->mesh->triangles[args->primID];
  const auto& v = state->mesh->vertices;
  const Eigen::Vector3d q =
      ClosestPointOnTriangle(state->p, v[tri[0]].cast<double>(), v[tri[1]].cast<double>(),
                             v[tri[2]].cast<double>());
  const double d = (q - state->p).norm();
  if (d > state->best->distance_m) return false;
  state->best->found = true;
  state->best->distance_m = d;
  state->best->triangle = args->primID;
  state->best->point = q;
  args->query->radius = static_cast<float>(d);
  return true;
}

// Collects every triangle whose bounds intersect the (fixed) query sphere.
bool CollectCallback(RTCPointQueryFunctionArguments* args) {
  static_cast<std::vector<std::uint32_t>*>(args->userPtr)->push_back(args->primID);
  return false;
}

// Embree culls in float: widen the sphere by a hair so a triangle exactly at the limit is kept.
float QueryRadius(double radius_m) {
  return std::isfinite(radius_m) ? static_cast<float>(radius_m) * (1.0f + 1e-6f) + 1e-7f
                                 : std::numeric_limits<float>::infinity();
}

RTCPointQuery PointQuery(const Eigen::Vector3d& p, double radius_m) {
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = QueryRadius(radius_m);
  return query;
}

}  // namespace

MeshDistanceQuery::MeshDistanceQuery(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.empty()) throw InputError("MeshDistanceQuery: the ground-truth mesh has no triangles");
  mesh.Validate().WithContext("MeshDistanceQuery: ground-truth mesh: ").ThrowIfError();
  impl_->mesh.vertices = mesh.vertices;
  impl_->mesh.triangles = mesh.triangles;

  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("MeshDistanceQuery: cannot create an Embree device");
  impl_->scene = rtcNewScene(impl_->device);
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    std::memcpy(vertices + 3 * i, mesh.vertices[i].data(), 3 * sizeof(float));
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
      mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(impl_->scene);
}

MeshDistanceQuery::~MeshDistanceQuery() = default;
MeshDistanceQuery::MeshDistanceQuery(MeshDistanceQuery&&) noexcept = default;
MeshDistanceQuery& MeshDistanceQuery::operator=(MeshDistanceQuery&&) noexcept = default;

ClosestSurfacePoint MeshDistanceQuery::Closest(const Eigen::Vector3d& p,
                                               double max_distance_m) const {
  ClosestSurfacePoint best;
  best.distance_m = max_distance_m;
  QueryState state{&impl_->mesh, p, &best};
  RTCPointQuery query = PointQuery(p, max_distance_m);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, ClosestPointCallback, &state);
  if (!best.found) best.distance_m = std::numeric_limits<double>::infinity();
  return best;
}

void MeshDistanceQuery::TrianglesNear(const Eigen::Vector3d& p, double radius_m,
                                      std::vector<std::uint32_t>* triangles) const {
  triangles->clear();
  RTCPointQuery query = PointQuery(p, radius_m);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, CollectCallback, triangles);
}

double MeshDistanceQuery::DistanceToTriangle(std::uint32_t triangle, const Eigen::Vector3d& p) const {
  const Eigen::Vector3i& tri = impl_->mesh.triangles[triangle];
  const auto& v = impl_->mesh.vertices;
  return PointTriangleDistance(p, v[tri[0]].cast<double>(), v[tri[1]].cast<double>(),
                               v[tri[2]].cast<double>());
}

}  // namespace reefmap
