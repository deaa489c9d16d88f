#include "reefmap/eval/render_map/map_render.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "reefmap/eval/plot/canvas.h"
#include "reefmap/core/geometry/angles.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {


bool FiniteVector(const Eigen::Vector3f& v) { return v.allFinite(); }

// Two unit vectors spanning the plane orthogonal to unit vector n.
void TangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* a, Eigen::Vector3d* b) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *a = n.cross(helper).normalized();
  *b = n.cross(*a);
}

struct Buffers {
  cv::Mat colour;  // CV_8UC3, BGR
  cv::Mat depth;   // CV_32F, z-depth, +inf = empty
};

void SplatElements(const MapCloud& map, const PinholeCamera& cam, const SE3d& T_C_W,
                   const MapRenderOptions& o, double min_radius_px, Buffers* buf, MapRenderStats* stats) {
  const Eigen::Matrix3d R_C_W = T_C_W.linear();
  const Eigen::Vector3d light = o.light_direction_C.normalized();
  for (std::size_t i = 0; i < map.elements.size(); ++i) {
    const MapElement& e = map.elements[i];
    if (!FiniteVector(e.p_W) || !std::isfinite(e.radius_m) || e.radius_m < 0.0f) {
      ++stats->elements_skipped;
      continue;
    }
    const Eigen::Vector3d p = T_C_W * e.p_W.cast<double>();
    if (!(p.z() > o.near_m)) {
      ++stats->elements_skipped;
      continue;
    }
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    const bool has_normal = FiniteVector(e.n_W) && e.n_W.squaredNorm() > 1e-12f;
    if (has_normal) {
      n = (R_C_W * e.n_W.cast<double>()).normalized();
      if (n.dot(p) > 0.0) {  // faces away from the viewer
        if (o.cull_back_faces) {
          ++stats->elements_culled;
          continue;
        }
        n = -n;
      }
    } else {
      n = -p.normalized();  // a disc facing the camera
    }
    const double r = e.radius_m;
    Eigen::Vector3d a, b;
    TangentBasis(n, &a, &b);
    // The disc lies inside its tangent square: the square's projected corners bound its pixels.
    double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min, v_min = u_min, v_max = -u_min;
    bool behind = false;
    for (int sa : {-1, 1}) {
      for (int sb : {-1, 1}) {
        const Eigen::Vector3d corner = p + r * (sa * a + sb * b);
        Eigen::Vector2d uv;
        if (!(corner.z() > o.near_m) || !cam.Project(corner, &uv)) {
          behind = true;
          continue;
        }
        u_min = std::min(u_min, uv.x());
        u_max = std::max(u_max, uv.x());
        v_min = std::min(v_min, uv.y());
        v_max = std::max(v_max, uv.y());
      }
    }
    if (behind) {
      ++stats->elements_skipped;
      continue;
    }
    Eigen::Vector2d centre_uv = Eigen::Vector2d::Zero();
    cam.Project(p, &centre_uv);
    u_min = std::min(u_min, centre_uv.x() - min_radius_px);
    u_max = std::max(u_max, centre_uv.x() + min_radius_px);
    v_min = std::min(v_min, centre_uv.y() - min_radius_px);
    v_max = std::max(v_max, centre_uv.y() + min_radius_px);
    const int x0 = std::max(0, static_cast<int>(std::ceil(u_min)));
    const int x1 = std::min(cam.width - 1, static_cast<int>(std::floor(u_max)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(v_min)));
    const int y1 = std::min(cam.height - 1, static_cast<int>(std::floor(v_max)));
    if (x0 > x1 || y0 > y1) {
      ++stats->elements_skipped;
      continue;
    }

    double intensity = 1.0;
    if (o.shade && has_normal) intensity = o.ambient + (1.0 - o.ambient) * std::abs(n.dot(light));
    const cv::Vec3b colour(cv::saturate_cast<std::uint8_t>(e.b * intensity),
                           cv::saturate_cast<std::uint8_t>(e.g * intensity),
                           cv::saturate_cast<std::uint8_t>(e.r * intensity));
    const double n_dot_p = n.dot(p);
    const double r2 = r * r;
    const double min_r2 = min_radius_px * min_radius_px;
    bool won = false;
    for (int y = y0; y <= y1; ++y) {
      float* depth_row = buf->depth.ptr<float>(y);
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector3d ray = cam.RayZ1(x, y);
        const double denom = n.dot(ray);
        double z = std::numeric_limits<double>::infinity();
        if (std::abs(denom) > 1e-12) {
          const double t = n_dot_p / denom;  // ray·t hits the disc plane; t is the z-depth
          if (t > 0.0 && (ray * t - p).squaredNorm() <= r2) z = t;
        }
        if (!std::isfinite(z)) {
          const double du = x - centre_uv.x(), dv = y - centre_uv.y();
          if (du * du + dv * dv > min_r2) continue;
          z = p.z();
        }
        if (z < depth_row[x]) {
          depth_row[x] = static_cast<float>(z);
          buf->colour.at<cv::Vec3b>(y, x) = colour;
          won = true;
        }
      }
    }
    if (won) ++stats->elements_drawn;
  }
}

// Darkens a pixel whose depth differs from a 4-neighbour's by more than `ratio` of its own (or
// that borders the background).
void OutlineDepthJumps(const cv::Mat& depth, double ratio, cv::Mat* colour) {
  cv::Mat out = colour->clone();
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      if (!std::isfinite(z)) continue;
      bool edge = false;
      const int dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
      for (int k = 0; k < 4 && !edge; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= depth.cols || ny >= depth.rows) continue;
        const float zn = depth.at<float>(ny, nx);
        edge = !std::isfinite(zn) || zn - z > ratio * z;  // only the nearer side darkens
      }
      if (edge) out.at<cv::Vec3b>(y, x) = colour->at<cv::Vec3b>(y, x) * 0.55;
    }
  }
  *colour = out;
}

cv::Scalar Bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }

void DrawPolyline(const MapPolyline3D& line, const PinholeCamera& cam, const SE3d& T_C_W, const cv::Mat& depth,
                  const MapRenderOptions& o, double scale, cv::Mat* colour) {
  if (line.points_W.empty()) return;
  const int thickness = std::max(1, static_cast<int>(std::lround(line.width_px * scale)));
  // Samples of the path, each with its pixel and whether the map hides it.
  struct Sample {
    cv::Point2d uv;
    bool visible;
  };
  std::vector<std::vector<Sample>> pieces(1);
  const auto add = [&](const Eigen::Vector3d& q_C) {
    Eigen::Vector2d uv;
    if (!(q_C.z() > o.near_m) || !cam.Project(q_C, &uv)) {
      if (!pieces.back().empty()) pieces.emplace_back();
      return;
    }
    bool visible = true;
    if (line.depth_test) {
      const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
      if (x >= 0 && y >= 0 && x < depth.cols && y < depth.rows) {
        visible = q_C.z() <= depth.at<float>(y, x) * 1.01 + 0.01;
      }
    }
    pieces.back().push_back({{uv.x(), uv.y()}, visible});
  };
  for (std::size_t k = 0; k < line.points_W.size(); ++k) {
    const Eigen::Vector3d b = T_C_W * line.points_W[k];
    if (k == 0) {
      add(b);
      continue;
    }
    const Eigen::Vector3d a = T_C_W * line.points_W[k - 1];
    Eigen::Vector2d ua, ub;
    double steps = 1.0;
    if (cam.Project(a, &ua) && cam.Project(b, &ub)) steps = std::ceil((ub - ua).norm());
    steps = std::clamp(steps, 1.0, 4096.0);
    for (int s = 1; s <= static_cast<int>(steps); ++s) add(a + (b - a) * (s / steps));
  }
  const Rgb hidden = Lighten(line.colour, 1.0 - line.occluded_opacity);
  constexpr int kShift = 4;
  const auto fixed = [](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * 16.0)), static_cast<int>(std::lround(p.y * 16.0)));
  };
  // Hidden runs first, visible runs over them.
  for (bool pass_visible : {false, true}) {
    if (!pass_visible && (!line.depth_test || line.occluded_opacity <= 0.0)) continue;
    for (const auto& piece : pieces) {
      for (std::size_t k = 1; k < piece.size(); ++k) {
        const bool visible = piece[k].visible && piece[k - 1].visible;
        if (visible != pass_visible) continue;
        cv::line(*colour, fixed(piece[k - 1].uv), fixed(piece[k].uv),
                 Bgr(pass_visible ? line.colour : hidden), thickness, cv::LINE_AA, kShift);
      }
    }
  }
  if (line.start_marker && !pieces.front().empty()) {
    const Sample& s = pieces.front().front();
    cv::circle(*colour, fixed(s.uv), static_cast<int>(std::lround(2.2 * thickness * 16.0)),
               Bgr(s.visible || !line.depth_test ? line.colour : hidden), cv::FILLED, cv::LINE_AA, kShift);
  }
}

Canvas Overlay(const MapRenderOptions& o, int width, int height) {
  Canvas c;
  c.width_px = width;
  c.height_px = height;
  constexpr double kFont = 16.0, kRow = 24.0, kSwatch = 14.0, kLineSample = 26.0;
  if (!o.legend.empty()) {
    double text_w = 0.0;
    bool any_line = false;
    for (const LegendEntry& e : o.legend) {
      text_w = std::max(text_w, TextWidthPx(e.name, kFont));
      any_line = any_line || e.line;
    }
    const double sample_w = any_line ? kLineSample : kSwatch;
    CanvasRect box;
    box.x = 10.5;
    box.y = 10.5;
    box.width = 12.0 + sample_w + 8.0 + text_w + 12.0;
    box.height = 10.0 + kRow * static_cast<double>(o.legend.size()) + 4.0;
    box.fill = {255, 255, 255};
    box.opacity = 0.85;
    box.stroked = true;
    box.stroke = {160, 160, 160};
    c.items.push_back(box);
    for (std::size_t k = 0; k < o.legend.size(); ++k) {
      const LegendEntry& e = o.legend[k];
      const double y = box.y + 10.0 + kRow * (static_cast<double>(k) + 0.5);
      const double x = box.x + 12.0;
      if (e.line) {
        CanvasPolyline p;
        p.points = {{x, y}, {x + sample_w, y}};
        p.colour = e.colour;
        p.width_px = 3.0;
        c.items.push_back(p);
      } else {
        CanvasRect swatch;
        swatch.x = x + 0.5 * (sample_w - kSwatch);
        swatch.y = y - 0.5 * kSwatch;
        swatch.width = swatch.height = kSwatch;
        swatch.fill = e.colour;
        swatch.stroked = true;
        swatch.stroke = {90, 90, 90};
        c.items.push_back(swatch);
      }
      CanvasText t;
      t.anchor = {x + sample_w + 8.0, y};
      t.text = e.name;
      t.size_px = kFont;
      t.colour = {30, 30, 30};
      c.items.push_back(t);
    }
  }
  if (!o.title.empty()) {
    CanvasText t;
    t.anchor = {0.5 * width, 22.0};
    t.text = o.title;
    t.size_px = 18.0;
    t.bold = true;
    t.align = TextAnchor::kMiddle;
    t.colour = {30, 30, 30};
    c.items.push_back(t);
  }
  return c;
}

}  // namespace

Status MapRenderOptions::Validate() const {
  if (!(ambient >= 0.0 && ambient <= 1.0)) return Status::Error("ambient must be in [0, 1]");
  if (!light_direction_C.allFinite() || light_direction_C.norm() < 1e-9) {
    return Status::Error("light_direction_C must be a finite non-zero vector");
  }
  if (!(min_radius_px >= 0.0 && min_radius_px <= 100.0)) return Status::Error("min_radius_px must be in [0, 100]");
  if (!(near_m > 0.0)) return Status::Error("near_m must be > 0");
  if (!(outline_jump_ratio > 0.0)) return Status::Error("outline_jump_ratio must be > 0");
  if (supersample < 1 || supersample > 4) return Status::Error("supersample must be in [1, 4]");
  return Status::Ok();
}

cv::Mat RenderMap(const MapCloud& map, const MapView& view, const std::vector<MapPolyline3D>& lines,
                  const MapRenderOptions& options, MapRenderStats* stats) {
  options.Validate().WithContext("map render: ").ThrowIfError();
  view.camera.Validate().WithContext("map render camera: ").ThrowIfError();
  if (!IsFinite(view.T_W_C)) throw InputError("map render: the camera pose is not finite");
  MapRenderStats local;
  if (stats == nullptr) stats = &local;
  *stats = {};

  const int k = options.supersample;
  const PinholeCamera cam = view.camera.Scaled(k);
  const SE3d T_C_W = Inverse(view.T_W_C);
  Buffers buf;
  buf.colour = cv::Mat(cam.height, cam.width, CV_8UC3, Bgr(options.background));
  buf.depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  SplatElements(map, cam, T_C_W, options, options.min_radius_px * k, &buf, stats);
  if (options.outline_depth_jumps) OutlineDepthJumps(buf.depth, options.outline_jump_ratio, &buf.colour);
  for (const MapPolyline3D& line : lines) DrawPolyline(line, cam, T_C_W, buf.depth, options, k, &buf.colour);

  cv::Mat image;
  if (k == 1) {
    image = buf.colour;
  } else {
    cv::resize(buf.colour, image, cv::Size(view.camera.width, view.camera.height), 0, 0, cv::INTER_AREA);
  }
  PaintCanvasOnto(Overlay(options, image.cols, image.rows), &image);
  return image;
}

void WriteMapRender(const fs::path& file, const MapCloud& map, const MapView& view,
                    const std::vector<MapPolyline3D>& lines, const MapRenderOptions& options) {
  FigureFormatOf(file);
  WritePngAtomically(RenderMap(map, view, lines, options), file);
}

Status ViewpointOptions::Validate() const {
  if (width_px < 16 || height_px < 16 || width_px > 16384 || height_px > 16384) {
    return Status::Error("width_px and height_px must be in [16, 16384]");
  }
  if (!(horizontal_fov_deg > 1.0 && horizontal_fov_deg < 170.0)) {
    return Status::Error("horizontal_fov_deg must be in (1, 170)");
  }
  if (!(elevation_deg >= -89.0 && elevation_deg <= 89.9)) return Status::Error("elevation_deg must be in [-89, 89.9]");
  if (!std::isfinite(azimuth_deg)) return Status::Error("azimuth_deg must be finite");
  if (!up_W.allFinite() || up_W.norm() < 1e-9) return Status::Error("up_W must be a finite non-zero vector");
  if (!(margin >= 0.0 && margin < 0.45)) return Status::Error("margin must be in [0, 0.45)");
  if (!(trim_fraction >= 0.0 && trim_fraction < 0.5)) return Status::Error("trim_fraction must be in [0, 0.5)");
  return Status::Ok();
}

Eigen::AlignedBox3d FramedBounds(const MapCloud& map, const std::vector<MapPolyline3D>& lines,
                                 double trim_fraction) {
  Eigen::AlignedBox3d box;
  std::vector<double> axis[3];
  for (const MapElement& e : map.elements) {
    if (!FiniteVector(e.p_W)) continue;
    for (int d = 0; d < 3; ++d) axis[d].push_back(e.p_W[d]);
  }
  if (!axis[0].empty()) {
    Eigen::Vector3d lo, hi;
    const std::size_t n = axis[0].size();
    const std::size_t cut = static_cast<std::size_t>(std::floor(trim_fraction * static_cast<double>(n)));
    for (int d = 0; d < 3; ++d) {
      std::vector<double>& v = axis[d];
      std::nth_element(v.begin(), v.begin() + cut, v.end());
      lo[d] = v[cut];
      std::nth_element(v.begin(), v.begin() + (n - 1 - cut), v.end());
      hi[d] = v[n - 1 - cut];
    }
    box.extend(lo);
    box.extend(hi);
  }
  for (const MapPolyline3D& line : lines) {
    for (const Eigen::Vector3d& p : line.points_W) {
      if (p.allFinite()) box.extend(p);
    }
  }
  return box;
}

MapView FrameBox(const Eigen::AlignedBox3d& box_W, const ViewpointOptions& o) {
  o.Validate().WithContext("viewpoint: ").ThrowIfError();
  if (box_W.isEmpty() || !box_W.min().allFinite() || !box_W.max().allFinite()) {
    throw InputError("viewpoint: nothing to frame (the map is empty and there is no path)");
  }
  const Eigen::Vector3d up = o.up_W.normalized();
  // A horizontal basis (e1, e2) around `up`; azimuth 0 is along e1 (world +x when up is +z).
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - up * up.x();
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - up * up.y();
  e1.normalize();
  const Eigen::Vector3d e2 = up.cross(e1);
  const double az = o.azimuth_deg * kDegToRad, el = o.elevation_deg * kDegToRad;
  const Eigen::Vector3d towards_camera =
      (std::cos(el) * (std::cos(az) * e1 + std::sin(az) * e2) + std::sin(el) * up).normalized();
  const Eigen::Vector3d forward = -towards_camera;
  Eigen::Vector3d right = forward.cross(up);
  if (right.norm() < 1e-9) right = forward.cross(e1);  // looking straight along up
  right.normalize();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d R_W_C;
  R_W_C.col(0) = right;
  R_W_C.col(1) = down;
  R_W_C.col(2) = forward;

  MapView view;
  PinholeCamera& cam = view.camera;
  cam.width = o.width_px;
  cam.height = o.height_px;
  cam.fx = cam.fy = 0.5 * o.width_px / std::tan(0.5 * o.horizontal_fov_deg * kDegToRad);
  cam.cx = 0.5 * o.width_px - 0.5;
  cam.cy = 0.5 * o.height_px - 0.5;

  const Eigen::Vector3d centre = box_W.center();
  const double radius = std::max(0.5 * box_W.diagonal().norm(), 1e-3);
  const double m_u = o.margin * o.width_px, m_v = o.margin * o.height_px;
  std::vector<Eigen::Vector3d> corners;
  for (int c = 0; c < 8; ++c) corners.push_back(box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  // Projected extent of the corners from distance d: false when one is behind the camera.
  const auto extent = [&](double d, double* u0, double* u1, double* v0, double* v1) {
    const SE3d T_C_W = Inverse(MakeSE3(R_W_C, centre + d * towards_camera));
    *u0 = *v0 = std::numeric_limits<double>::infinity();
    *u1 = *v1 = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& corner : corners) {
      Eigen::Vector2d uv;
      if (!cam.Project(T_C_W * corner, &uv)) return false;
      *u0 = std::min(*u0, uv.x());
      *u1 = std::max(*u1, uv.x());
      *v0 = std::min(*v0, uv.y());
      *v1 = std::max(*v1, uv.y());
    }
    return true;
  };
  const auto fits = [&](double d) {
    double u0, u1, v0, v1;
    return extent(d, &u0, &u1, &v0, &v1) && u0 >= m_u - 0.5 && u1 <= o.width_px - 0.5 - m_u &&
           v0 >= m_v - 0.5 && v1 <= o.height_px - 0.5 - m_v;
  };
  // Fit the distance, then centre the box's image by moving the principal point; centring keeps
  // a fitting box inside the margins, and a few rounds make the fit tight.
  double d = radius;
  for (int round = 0; round < 6; ++round) {
    double lo = radius * 1e-3, hi = radius * 2.0;
    while (!fits(hi) && hi < radius * 1e6) hi *= 2.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? hi : lo) = mid;
    }
    d = hi;
    double u0, u1, v0, v1;
    if (extent(d, &u0, &u1, &v0, &v1)) {
      cam.cx += 0.5 * (o.width_px - 1.0) - 0.5 * (u0 + u1);
      cam.cy += 0.5 * (o.height_px - 1.0) - 0.5 * (v0 + v1);
    }
  }
  view.T_W_C = MakeSE3(R_W_C, centre + d * towards_camera);
  return view;
}

MapView DefaultMapView(const MapCloud& map, const std::vector<MapPolyline3D>& lines,
                       const ViewpointOptions& options) {
  options.Validate().WithContext("viewpoint: ").ThrowIfError();
  return FrameBox(FramedBounds(map, lines, options.trim_fraction), options);
}

}  // namespace reefmap
