#include "reefmap/datasets/render/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "reefmap/core/class_list.h"
#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {

constexpr int kTile = 4;  // 4×4 pixels = one 16-ray packet
// With a dynamic object the top-level scene holds two instances: 0 = static scene, 1 = object.
constexpr unsigned kDynamicInstance = 1;

// Per-triangle attributes the shading loop reads, copied out of the mesh. Lambertian shading
// depends only on the face normal, so each triangle's shaded colour is precomputed for both
// sides; the dynamic object's table is refreshed whenever its pose changes.
struct SurfaceTable {
  std::vector<std::uint16_t> class_ids;
  std::vector<std::uint16_t> instance_ids;
  std::vector<Rgb8> albedo;
  std::vector<Eigen::Vector3f> normals;  // unit face normals in the mesh's own frame
  std::vector<Eigen::Vector3f> normals_W;  // rotated into the world frame
  std::vector<Rgb8> shaded_front;  // albedo · (ambient + intensity · max(0, −n·l)), seen from the front
  std::vector<Rgb8> shaded_back;   // the same with −n, for triangles seen from behind
  // Smooth shading only: 3 unit shading normals per triangle (corner k of triangle i at 3i + k),
  // mesh frame and world frame.
  std::vector<Eigen::Vector3f> corner_normals;
  std::vector<Eigen::Vector3f> corner_normals_W;
};

// Per-corner shading normals: the area-weighted mean of the face normals at the corner's vertex
// whose direction lies within `crease_deg` of the corner's own face. Vertices at the same
// position count as one (a sphere's pole, the seams of appended parts).
std::vector<Eigen::Vector3f> CornerNormals(const TriangleMesh& mesh,
                                           const std::vector<Eigen::Vector3f>& face_normals,
                                           double crease_deg) {
  const std::size_t n = mesh.num_triangles();
  struct PositionHash {
    std::size_t operator()(const std::array<std::uint32_t, 3>& b) const {
      return (std::size_t(b[0]) * 73856093u) ^ (std::size_t(b[1]) * 19349663u) ^ (std::size_t(b[2]) * 83492791u);
    }
  };
  std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, PositionHash> welded;
  std::vector<std::uint32_t> point_of(mesh.num_vertices());
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i) {
    std::array<std::uint32_t, 3> bits;
    std::memcpy(bits.data(), mesh.vertices[i].data(), sizeof(bits));
    point_of[i] = welded.emplace(bits, static_cast<std::uint32_t>(welded.size())).first->second;
  }
  std::vector<std::vector<std::uint32_t>> faces_at(welded.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) faces_at[point_of[mesh.triangles[i][k]]].push_back(static_cast<std::uint32_t>(i));
  }
  const float min_cos = static_cast<float>(std::cos(crease_deg * 3.14159265358979323846 / 180.0));
  std::vector<Eigen::Vector3f> corners(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (std::uint32_t j : faces_at[point_of[mesh.triangles[i][k]]]) {
        if (face_normals[j].dot(face_normals[i]) >= min_cos) sum += mesh.FaceNormalScaled(j);
      }
      const float norm = sum.norm();
      corners[3 * i + k] = norm > 0.0f ? Eigen::Vector3f(sum / norm) : face_normals[i];
    }
  }
  return corners;
}

// The shading normal at barycentrics (bu, bv) of triangle `prim`: the interpolated corner
// normals with smooth shading, else the face normal n_W (both flipped to the viewer's side).
// Interpolated normals can turn away from the camera at silhouettes; there the face's is kept.
Eigen::Vector3f ShadingNormal(const SurfaceTable& surfaces, unsigned prim, float bu, float bv,
                              bool back, const Eigen::Vector3f& n_W,
                              const Eigen::Vector3f& to_camera_W) {
  if (surfaces.corner_normals_W.empty()) return n_W;
  const Eigen::Vector3f* c = &surfaces.corner_normals_W[3 * static_cast<std::size_t>(prim)];
  Eigen::Vector3f s = ((1.0f - bu - bv) * c[0] + bu * c[1] + bv * c[2]).normalized();
  if (back) s = -s;
  return s.allFinite() && s.dot(to_camera_W) > 0.0f ? s : n_W;
}

// What the per-pixel shading needs of the options, in single precision.
struct PixelLights {
  Eigen::Vector3f to_sun_W;  // direction towards the directional light (unit)
  float sun = 0.0f;          // its diffuse weight
  float ambient = 0.0f;
  Eigen::Vector3f lamp_W;    // lamp position
  float lamp_r2 = 0.0f;      // point_light_intensity · point_light_reference_m² (0: no lamp)
  float specular = 0.0f;     // k_s
  float exponent = 1.0f;     // s
};

PixelLights MakePixelLights(const RenderOptions& o) {
  PixelLights l;
  l.to_sun_W = -o.light_direction_W.normalized().cast<float>();
  l.sun = static_cast<float>(o.light_intensity);
  l.ambient = static_cast<float>(o.ambient);
  l.lamp_W = o.point_light_W.cast<float>();
  l.lamp_r2 = static_cast<float>(o.point_light_intensity * o.point_light_reference_m *
                                 o.point_light_reference_m);
  l.specular = static_cast<float>(o.specular_weight);
  l.exponent = static_cast<float>(o.specular_exponent);
  return l;
}

// Linear radiance (per channel, ≥ 0, 1 = white) of a surface point p_W with unit shading normal
// n_W (facing the camera) and albedo, seen from the unit direction to_camera_W; the equation is
// in render_options.h.
Eigen::Array3f ShadePixel(const PixelLights& l, const Rgb8& albedo, const Eigen::Vector3f& n_W,
                          const Eigen::Vector3f& p_W, const Eigen::Vector3f& to_camera_W) {
  float diffuse = l.ambient, highlight = 0.0f;
  const auto add_light = [&](const Eigen::Vector3f& to_light, float irradiance) {
    const float cos_in = n_W.dot(to_light);
    if (cos_in <= 0.0f || irradiance <= 0.0f) return;
    diffuse += irradiance * cos_in;
    if (l.specular > 0.0f) {
      const Eigen::Vector3f half = (to_light + to_camera_W).normalized();
      highlight += irradiance * std::pow(std::max(0.0f, n_W.dot(half)), l.exponent);
    }
  };
  add_light(l.to_sun_W, l.sun);
  if (l.lamp_r2 > 0.0f) {
    const Eigen::Vector3f d = l.lamp_W - p_W;
    const float d2 = d.squaredNorm();
    constexpr float kSoftening2 = 0.01f;  // (0.1 m)²
    add_light(d / std::sqrt(std::max(d2, 1e-12f)), l.lamp_r2 / (d2 + kSoftening2));
  }
  const Eigen::Array3f a(albedo[0] / 255.0f, albedo[1] / 255.0f, albedo[2] / 255.0f);
  return a * diffuse + l.specular * highlight;
}

std::uint8_t ToByte(float x) {
  return static_cast<std::uint8_t>(std::min(std::max(x, 0.0f), 1.0f) * 255.0f + 0.5f);
}

void ShadeSurfaces(const RenderOptions& o, const Eigen::Matrix3f& R_W_M, SurfaceTable* t) {
  const Eigen::Vector3f light_W = o.light_direction_W.normalized().cast<float>();
  const std::size_t n = t->normals.size();
  t->normals_W.resize(n);
  t->shaded_front.resize(n);
  t->shaded_back.resize(n);
  t->corner_normals_W.resize(t->corner_normals.size());
  for (std::size_t k = 0; k < t->corner_normals.size(); ++k) {
    t->corner_normals_W[k] = R_W_M * t->corner_normals[k];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f n_W = R_W_M * t->normals[i];
    t->normals_W[i] = n_W;
    const float lambert = -n_W.dot(light_W);
    const float front = static_cast<float>(o.ambient + o.light_intensity * std::max(0.0f, lambert));
    const float back = static_cast<float>(o.ambient + o.light_intensity * std::max(0.0f, -lambert));
    for (int c = 0; c < 3; ++c) {
      t->shaded_front[i][c] = ToByte(t->albedo[i][c] / 255.0f * front);
      t->shaded_back[i][c] = ToByte(t->albedo[i][c] / 255.0f * back);
    }
  }
}

SurfaceTable MakeSurfaceTable(const TriangleMesh& mesh, const RenderOptions& o,
                              const Eigen::Matrix3f& R_W_M) {
  SurfaceTable t{mesh.class_ids, mesh.instance_ids, mesh.colors, {}, {}, {}, {}, {}, {}};
  t.normals.resize(mesh.num_triangles());
  for (std::size_t i = 0; i < mesh.num_triangles(); ++i) t.normals[i] = mesh.FaceNormal(i);
  if (o.smooth_shading_crease_deg > 0.0) {
    t.corner_normals = CornerNormals(mesh, t.normals, o.smooth_shading_crease_deg);
  }
  ShadeSurfaces(o, R_W_M, &t);
  return t;
}

void ValidateMesh(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.empty()) throw InputError(what + ": mesh has no triangles");
  mesh.Validate().WithContext(what + ": ").ThrowIfError();
}

RTCScene BuildTriangleScene(RTCDevice device, const TriangleMesh& mesh, RTCBuildQuality quality) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, quality);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, quality);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      mesh.num_vertices()));
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i) {
    std::memcpy(vertices + 3 * i, mesh.vertices[i].data(), 3 * sizeof(float));
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
      mesh.num_triangles()));
  for (std::size_t i = 0; i < mesh.num_triangles(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  return scene;
}

void SetInstanceTransform(RTCGeometry instance, const SE3d& T) {
  float xfm[12];  // column-major 3×4
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) xfm[3 * c + r] = static_cast<float>(T.matrix()(r, c));
  }
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
  rtcCommitGeometry(instance);
}

}  // namespace

struct Renderer::Impl {
  RTCDevice device = nullptr;
  RTCScene static_scene = nullptr;
  RTCScene dynamic_scene = nullptr;
  RTCScene top_scene = nullptr;  // two instances; only exists with a dynamic object
  RTCGeometry dynamic_instance = nullptr;
  SurfaceTable static_surfaces;
  SurfaceTable dynamic_surfaces;
  SE3d T_W_O = SE3d::Identity();
  std::size_t num_static_triangles = 0;
  double static_top_z = 0.0;     // bounding-box top of the static scene
  double static_bottom_z = 0.0;  // bounding-box bottom
  std::unique_ptr<std::atomic<std::uint8_t>[]> seen;

  ~Impl() {
    if (top_scene) rtcReleaseScene(top_scene);
    if (dynamic_scene) rtcReleaseScene(dynamic_scene);
    if (static_scene) rtcReleaseScene(static_scene);
    if (device) rtcReleaseDevice(device);
  }
};

Renderer::Renderer(const TriangleMesh& scene, const RenderOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Validate().WithContext("render.").ThrowIfError();
  ValidateMesh(scene, "render scene");
  impl_->device = rtcNewDevice(nullptr);
  if (impl_->device == nullptr) {
    throw std::runtime_error("Embree: rtcNewDevice failed (error " +
                             std::to_string(rtcGetDeviceError(nullptr)) + ")");
  }
  impl_->static_scene = BuildTriangleScene(impl_->device, scene, RTC_BUILD_QUALITY_HIGH);
  impl_->static_surfaces = MakeSurfaceTable(scene, options_, Eigen::Matrix3f::Identity());
  impl_->num_static_triangles = scene.num_triangles();
  float z_min = std::numeric_limits<float>::infinity(), z_max = -z_min;
  for (const auto& v : scene.vertices) {
    z_min = std::min(z_min, v.z());
    z_max = std::max(z_max, v.z());
  }
  impl_->static_bottom_z = z_min;
  impl_->static_top_z = z_max;
  impl_->seen = std::make_unique<std::atomic<std::uint8_t>[]>(impl_->num_static_triangles);
  ResetSeen();
}

Renderer::~Renderer() = default;

void Renderer::SetDynamicObject(const TriangleMesh& object, const SE3d& T_W_O) {
  ValidateMesh(object, "dynamic object");
  Impl& m = *impl_;
  if (m.top_scene) rtcReleaseScene(m.top_scene);
  if (m.dynamic_scene) rtcReleaseScene(m.dynamic_scene);
  m.dynamic_scene = BuildTriangleScene(m.device, object, RTC_BUILD_QUALITY_MEDIUM);
  m.dynamic_surfaces = MakeSurfaceTable(object, options_, T_W_O.rotation().cast<float>());
  m.top_scene = rtcNewScene(m.device);
  rtcSetSceneFlags(m.top_scene, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(m.top_scene, RTC_BUILD_QUALITY_LOW);
  const RTCScene children[2] = {m.static_scene, m.dynamic_scene};
  for (unsigned id = 0; id < 2; ++id) {
    RTCGeometry instance = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, children[id]);
    SetInstanceTransform(instance, id == kDynamicInstance ? T_W_O : SE3d::Identity());
    rtcAttachGeometryByID(m.top_scene, instance, id);
    if (id == kDynamicInstance) m.dynamic_instance = instance;
    rtcReleaseGeometry(instance);  // the scene keeps its reference
  }
  m.T_W_O = T_W_O;
  rtcCommitScene(m.top_scene);
}

void Renderer::SetDynamicObjectPose(const SE3d& T_W_O) {
  Impl& m = *impl_;
  if (!m.top_scene) {
    throw std::logic_error("Renderer::SetDynamicObjectPose called before SetDynamicObject");
  }
  m.T_W_O = T_W_O;
  ShadeSurfaces(options_, T_W_O.rotation().cast<float>(), &m.dynamic_surfaces);
  SetInstanceTransform(m.dynamic_instance, T_W_O);
  rtcCommitScene(m.top_scene);
}

bool Renderer::IntersectStatic(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                               double max_t, double* t) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin_W.x());
  rh.ray.org_y = static_cast<float>(origin_W.y());
  rh.ray.org_z = static_cast<float>(origin_W.z());
  rh.ray.dir_x = static_cast<float>(direction_W.x());
  rh.ray.dir_y = static_cast<float>(direction_W.y());
  rh.ray.dir_z = static_cast<float>(direction_W.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = static_cast<float>(max_t);
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->static_scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  *t = rh.ray.tfar;
  return true;
}

double Renderer::TopSurfaceHeight(double x_m, double y_m) const {
  const double top = impl_->static_top_z + 1.0;
  const double span = top - impl_->static_bottom_z + 1.0;
  // Embree's triangle test is not watertight: a vertical ray exactly through an edge shared by
  // two triangles (a heightfield's grid lines) can miss both. Retry a few rays 0.1 mm away,
  // which is far below any mesh's resolution; only when all miss is there no surface.
  constexpr double kJitter = 1e-4;
  const double offsets[5][2] = {{0.0, 0.0},
                                {kJitter, 0.61 * kJitter},
                                {-0.73 * kJitter, kJitter},
                                {-kJitter, -0.37 * kJitter},
                                {0.29 * kJitter, -kJitter}};
  for (const auto& d : offsets) {
    double t = 0.0;
    if (IntersectStatic(Eigen::Vector3d(x_m + d[0], y_m + d[1], top), -Eigen::Vector3d::UnitZ(),
                        span, &t)) {
      return top - t;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

bool Renderer::has_dynamic_object() const { return impl_->top_scene != nullptr; }

std::vector<std::uint8_t> Renderer::SeenTriangles() const {
  std::vector<std::uint8_t> out(impl_->num_static_triangles);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = impl_->seen[i].load(std::memory_order_relaxed);
  }
  return out;
}

void Renderer::ResetSeen() {
  for (std::size_t i = 0; i < impl_->num_static_triangles; ++i) {
    impl_->seen[i].store(0, std::memory_order_relaxed);
  }
}

RenderedFrame Renderer::Render(const PinholeCamera& camera, const SE3d& T_W_C) {
  camera.Validate().WithContext("camera: ").ThrowIfError();
  if (!IsFinite(T_W_C)) throw InputError("render: camera pose T_W_C is not finite");
  const auto start = std::chrono::steady_clock::now();
  const Impl& m = *impl_;
  const RenderOptions& o = options_;
  const int W = camera.width, H = camera.height;

  RenderedFrame out;
  out.depth_m.create(H, W, CV_32FC1);
  out.labels.create(H, W, CV_16UC1);
  if (o.render_rgb) out.rgb.create(H, W, CV_8UC3);
  if (o.render_instances) out.instances.create(H, W, CV_16UC1);
  if (o.render_normals) out.normals_C.create(H, W, CV_32FC3);

  const bool dynamic = m.top_scene != nullptr;
  const RTCScene traced = dynamic ? m.top_scene : m.static_scene;
  const Eigen::Matrix3f R_W_C = T_W_C.rotation().cast<float>();
  const Eigen::Matrix3f R_C_W = R_W_C.transpose();
  const Eigen::Vector3f origin_W = T_W_C.translation().cast<float>();
  const float near = static_cast<float>(o.near_clip_m), far = static_cast<float>(o.far_clip_m);
  const Eigen::Array3d background = o.underwater ? o.veiling_light_rgb : o.background_rgb;
  const Rgb8 background_rgb8{ToByte(static_cast<float>(background[0])),
                             ToByte(static_cast<float>(background[1])),
                             ToByte(static_cast<float>(background[2]))};
  const Eigen::Array3f attenuation = o.attenuation_rgb_per_m.cast<float>();
  const Eigen::Array3f backscatter = o.backscatter_rgb_per_m.cast<float>();
  const Eigen::Array3f veiling = o.veiling_light_rgb.cast<float>();
  const bool per_pixel = o.per_pixel_shading();
  const PixelLights lights = MakePixelLights(o);
  const bool record_seen = o.record_seen;
  std::atomic<std::uint8_t>* seen = m.seen.get();

  // Camera-frame ray components per column and row (the ray is (x_u, y_v, 1)).
  std::vector<float> ray_x(W), ray_y(H);
  for (int u = 0; u < W; ++u) ray_x[u] = static_cast<float>((u - camera.cx) / camera.fx);
  for (int v = 0; v < H; ++v) ray_y[v] = static_cast<float>((v - camera.cy) / camera.fy);

  const int tiles_x = (W + kTile - 1) / kTile;
  const int tiles_y = (H + kTile - 1) / kTile;
  std::atomic<std::int64_t> total_hits{0}, total_backface_hits{0}, total_dynamic_hits{0};

  // One row of tiles per chunk; the counts are integers, so their sum does not depend on the
  // order in which rows finish.
  ParallelFor(0, tiles_y, 1, o.num_threads, [&](int ty) {
    std::int64_t hits = 0, backface_hits = 0, dynamic_hits = 0;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    for (int tx = 0; tx < tiles_x; ++tx) {
      for (int i = 0; i < 16; ++i) {
        const int u = tx * kTile + (i & 3), v = ty * kTile + (i >> 2);
        const bool inside = u < W && v < H;
        valid[i] = inside ? -1 : 0;
        const Eigen::Vector3f dir_W =
            inside ? Eigen::Vector3f(R_W_C * Eigen::Vector3f(ray_x[u], ray_y[v], 1.0f))
                   : Eigen::Vector3f(R_W_C.col(2));
        packet.ray.org_x[i] = origin_W.x();
        packet.ray.org_y[i] = origin_W.y();
        packet.ray.org_z[i] = origin_W.z();
        packet.ray.dir_x[i] = dir_W.x();
        packet.ray.dir_y[i] = dir_W.y();
        packet.ray.dir_z[i] = dir_W.z();
        packet.ray.tnear[i] = near;
        packet.ray.tfar[i] = far;
        packet.ray.time[i] = 0.0f;
        packet.ray.mask[i] = 0xFFFFFFFFu;
        packet.ray.id[i] = static_cast<unsigned>(i);
        packet.ray.flags[i] = 0;
        packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, traced, &context, &packet);

      for (int i = 0; i < 16; ++i) {
        if (!valid[i]) continue;
        const int u = tx * kTile + (i & 3), v = ty * kTile + (i >> 2);
        float* depth = out.depth_m.ptr<float>(v) + u;
        std::uint16_t* label = out.labels.ptr<std::uint16_t>(v) + u;
        if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
          *depth = 0.0f;
          *label = kUnknownClassId;
          if (o.render_rgb) {
            std::memcpy(out.rgb.ptr<std::uint8_t>(v) + 3 * u, background_rgb8.data(), 3);
          }
          if (o.render_instances) out.instances.ptr<std::uint16_t>(v)[u] = kNoInstanceId;
          if (o.render_normals) out.normals_C.ptr<cv::Vec3f>(v)[u] = cv::Vec3f(0, 0, 0);
          continue;
        }
        const bool on_dynamic = dynamic && packet.hit.instID[0][i] == kDynamicInstance;
        const unsigned prim = packet.hit.primID[i];
        const SurfaceTable& surfaces = on_dynamic ? m.dynamic_surfaces : m.static_surfaces;
        ++hits;
        if (on_dynamic) {
          ++dynamic_hits;
        } else if (record_seen) {
          seen[prim].store(1, std::memory_order_relaxed);
        }
        const Eigen::Vector3f dir_W(packet.ray.dir_x[i], packet.ray.dir_y[i], packet.ray.dir_z[i]);
        Eigen::Vector3f n_W = surfaces.normals_W[prim];
        const bool back = n_W.dot(dir_W) > 0.0f;
        if (back) {
          ++backface_hits;
          n_W = -n_W;
        }
        const float z = packet.ray.tfar[i];
        *depth = z;
        *label = surfaces.class_ids[prim];
        if (o.render_instances) out.instances.ptr<std::uint16_t>(v)[u] = surfaces.instance_ids[prim];
        if (o.render_normals) {
          const Eigen::Vector3f n_C = R_C_W * n_W;
          out.normals_C.ptr<cv::Vec3f>(v)[u] = cv::Vec3f(n_C.x(), n_C.y(), n_C.z());
        }
        if (o.render_rgb) {
          std::uint8_t* px = out.rgb.ptr<std::uint8_t>(v) + 3 * u;
          const Rgb8& flat = back ? surfaces.shaded_back[prim] : surfaces.shaded_front[prim];
          if (!per_pixel && !o.underwater) {
            std::memcpy(px, flat.data(), 3);  // the precomputed bytes, exactly
          } else {
            Eigen::Array3f radiance = Eigen::Array3f(flat[0], flat[1], flat[2]) / 255.0f;
            if (per_pixel) {
              const Eigen::Vector3f to_camera_W = -dir_W.normalized();
              const Eigen::Vector3f n_shade = ShadingNormal(surfaces, prim, packet.hit.u[i],
                                                            packet.hit.v[i], back, n_W, to_camera_W);
              radiance = ShadePixel(lights, surfaces.albedo[prim], n_shade, origin_W + z * dir_W,
                                    to_camera_W);
            }
            const float range = z * dir_W.norm();
            for (int c = 0; c < 3; ++c) {
              px[c] = ToByte(o.underwater ? radiance[c] * std::exp(-attenuation[c] * range) +
                                                veiling[c] * (1.0f - std::exp(-backscatter[c] * range))
                                          : radiance[c]);
            }
          }
        }
      }
    }
    total_hits += hits;
    total_backface_hits += backface_hits;
    total_dynamic_hits += dynamic_hits;
  });

  const std::int64_t hits = total_hits, backface_hits = total_backface_hits;
  out.stats.rays = static_cast<std::int64_t>(W) * H;
  out.stats.hits = hits;
  out.stats.backface_hits = backface_hits;
  out.stats.dynamic_hits = total_dynamic_hits;
  out.stats.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (hits > 0 && static_cast<double>(backface_hits) > o.max_backface_fraction * hits) {
    std::ostringstream msg;
    msg << "render: camera is inside geometry (" << backface_hits << " of " << hits
        << " hit rays see back faces; render.max_backface_fraction = " << o.max_backface_fraction
        << ")";
    throw InputError(msg.str());
  }
  return out;
}

}  // namespace reefmap
