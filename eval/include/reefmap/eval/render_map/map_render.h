#pragma once
// Renders a map (surfels, voxel centres: points with a normal, a radius and a colour) to an image
// from a virtual pinhole camera by z-buffered disc splatting: every element is a disc of its
// radius in the plane of its normal, intersected exactly with each pixel's ray, so oblique discs
// become ellipses and intersecting discs occlude each other per pixel. Elements without a normal
// are discs facing the camera. Optional: Lambert shading, back-face culling (to look into a room
// through its near walls, whose surfels face inwards), depth-jump outlines, 3D polylines such as a
// camera path (depth-tested, hidden parts drawn faint), a title and a colour legend.
//
// An empty map renders as the background (plus lines, legend and title); DefaultMapView throws
// for it, because there is nothing to frame.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/plot/palette.h"

namespace reefmap {

// The virtual camera: its intrinsics give the image size; T_W_C follows the camera-frame
// convention (z forward, x right, y down).
struct MapView {
  PinholeCamera camera;
  SE3d T_W_C = SE3d::Identity();
};

struct MapPolyline3D {
  std::vector<Eigen::Vector3d> points_W;
  Rgb colour{0, 170, 0};
  double width_px = 2.0;
  bool depth_test = true;          // false: drawn on top of the map
  double occluded_opacity = 0.3;   // with depth_test, hidden parts at this opacity (0 hides them)
  bool start_marker = true;        // a dot at the first point (where the path begins)
};

struct LegendEntry {
  std::string name;
  Rgb colour;
  bool line = false;  // a line sample (a path) instead of a filled square (a class)
};

struct MapRenderOptions {
  Rgb background{255, 255, 255};
  bool shade = true;               // Lambert shading from the element normal (two-sided)
  // Direction towards the light in the camera frame: from the upper left, behind the viewer.
  Eigen::Vector3d light_direction_C{-0.4, -0.7, -1.0};
  double ambient = 0.45;           // share of the light without direction, [0, 1]
  bool cull_back_faces = true;     // discs whose normal faces away from the viewer are skipped
  double min_radius_px = 0.75;     // every element covers at least the pixels this close to its centre
  double near_m = 0.01;            // elements with a disc corner nearer than this are skipped
  bool outline_depth_jumps = true; // darken pixels where the depth jumps (silhouettes)
  double outline_jump_ratio = 0.04;  // relative depth difference counted as a jump
  int supersample = 2;             // render at k × the size and average down (anti-aliasing)
  std::string title;               // top centre, "" = none
  std::vector<LegendEntry> legend; // top left, "" = none

  Status Validate() const;
};

struct MapRenderStats {
  std::size_t elements_drawn = 0;    // elements that won at least one pixel
  std::size_t elements_culled = 0;   // back faces
  std::size_t elements_skipped = 0;  // non-finite, behind the camera or outside the image
};

// The image (8-bit BGR, the camera's size). Throws InputError for invalid options or camera.
cv::Mat RenderMap(const MapCloud& map, const MapView& view, const std::vector<MapPolyline3D>& lines,
                  const MapRenderOptions& options, MapRenderStats* stats = nullptr);

// RenderMap written as PNG atomically; throws InputError naming the file.
void WriteMapRender(const std::filesystem::path& file, const MapCloud& map, const MapView& view,
                    const std::vector<MapPolyline3D>& lines, const MapRenderOptions& options);

struct ViewpointOptions {
  int width_px = 1200;
  int height_px = 900;
  double horizontal_fov_deg = 50.0;
  double elevation_deg = 45.0;     // line of sight below the horizontal (90 = straight down)
  double azimuth_deg = -120.0;     // where the camera stands, around up_W from +x (world frame)
  Eigen::Vector3d up_W{0.0, 0.0, 1.0};
  double margin = 0.04;            // fraction of the image kept free at each border
  double trim_fraction = 0.002;    // elements beyond this quantile per axis do not widen the view

  Status Validate() const;
};

// Elements (trimmed per axis by `trim_fraction`, see ViewpointOptions) and every polyline point.
// Empty when there is nothing finite.
Eigen::AlignedBox3d FramedBounds(const MapCloud& map, const std::vector<MapPolyline3D>& lines,
                                 double trim_fraction);

// A camera looking at the box centre from azimuth/elevation, as near as keeps every box corner
// inside the margins, with the principal point shifted so the box appears centred. Throws
// InputError for an empty box or invalid options.
MapView FrameBox(const Eigen::AlignedBox3d& box_W, const ViewpointOptions& options);

// FrameBox(FramedBounds(map, lines, options.trim_fraction), options).
MapView DefaultMapView(const MapCloud& map, const std::vector<MapPolyline3D>& lines,
                       const ViewpointOptions& options = {});

}  // namespace reefmap
