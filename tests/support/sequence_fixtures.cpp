#include "support/sequence_fixtures.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/io/tum_files.h"
#include "support/temp_dir.h"

namespace reefmap::testing {
namespace fs = std::filesystem;

namespace {

std::string Stamp(double t) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(6) << t;
  return s.str();
}

std::string TumPoseLine(double t, const SE3d& T) {
  std::ostringstream s;
  s << Stamp(t) << std::setprecision(9);
  for (double x : ToTum(T)) s << ' ' << x;
  return s.str() + "\n";
}

}  // namespace

std::vector<double> WriteTumFixture(const fs::path& folder, const TumFixtureOptions& o) {
  PinholeCamera cam;
  cam.width = o.width;
  cam.height = o.height;
  fs::create_directories(folder / "rgb");
  fs::create_directories(folder / "depth");
  std::string rgb_txt = "# color images\n# timestamp filename\n";
  std::string depth_txt = "# depth maps\n# timestamp filename\n";
  std::vector<double> stamps;
  const double t0 = 1305031102.175304;
  for (std::size_t i = 0; i < o.frames + o.extra_depth; ++i) {
    const double t = t0 + static_cast<double>(i) / o.rate_hz;
    const Frame f = MakeSyntheticFrame(cam, i, t);
    const double td = t + o.depth_offset_s + ((i % 2) ? o.jitter_s : -o.jitter_s);
    if (i < o.frames) {
      WriteRgbPng(folder / "rgb" / (Stamp(t) + ".png"), f.rgb);
      rgb_txt += Stamp(t) + " rgb/" + Stamp(t) + ".png\n";
      stamps.push_back(t);
    }
    WriteDepthPng(folder / "depth" / (Stamp(td) + ".png"), f.depth_m, 5000.0);
    depth_txt += Stamp(td) + " depth/" + Stamp(td) + ".png\n";
  }
  std::string gt = "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
  const double t_end = t0 + static_cast<double>(o.frames) / o.rate_hz;
  for (double t = t0 - 0.01; t <= t_end; t += 1.0 / o.gt_rate_hz) gt += TumPoseLine(t, SyntheticPose(t - t0));
  WriteTextFile(folder / "rgb.txt", rgb_txt);
  WriteTextFile(folder / "depth.txt", depth_txt);
  WriteTextFile(folder / "groundtruth.txt", gt);
  return stamps;
}

void WriteIclTumFixture(const fs::path& folder, std::size_t frames, int width, int height) {
  PinholeCamera cam;
  cam.width = width;
  cam.height = height;
  fs::create_directories(folder / "rgb");
  fs::create_directories(folder / "depth");
  std::string assoc, gt;
  for (std::size_t i = 0; i < frames; ++i) {
    const Frame f = MakeSyntheticFrame(cam, i, static_cast<double>(i));
    const std::string n = std::to_string(i);
    WriteRgbPng(folder / "rgb" / (n + ".png"), f.rgb);
    WriteDepthPng(folder / "depth" / (n + ".png"), f.depth_m, 5000.0);
    assoc += n + " depth/" + n + ".png " + n + " rgb/" + n + ".png\n";
    gt += TumPoseLine(static_cast<double>(i), f.T_W_C);
  }
  WriteTextFile(folder / "associations.txt", assoc);
  WriteTextFile(folder / "livingRoom0.gt.freiburg", gt);
}

void WriteIclRawFixture(const fs::path& folder, std::size_t frames, int width, int height,
                        double plane_z_m) {
  PinholeCamera cam;  // ICL-NUIM intrinsics scaled to the fixture size
  cam.fx = 481.2 * width / 640.0;
  cam.fy = -480.0 * height / 480.0;
  cam.cx = (width - 1) / 2.0;
  cam.cy = (height - 1) / 2.0;
  cam.width = width;
  cam.height = height;
  fs::create_directories(folder);
  for (std::size_t i = 0; i < frames; ++i) {
    std::ostringstream base;
    base << "scene_00_" << std::setw(4) << std::setfill('0') << i;
    Frame f = MakeSyntheticFrame(cam, i, static_cast<double>(i));
    WriteRgbPng(folder / (base.str() + ".png"), f.rgb);
    std::ostringstream depth;
    depth << std::setprecision(9);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) depth << cam.RayZ1(u, v).norm() * plane_z_m << ' ';
    }
    WriteTextFile(folder / (base.str() + ".depth"), depth.str());
    std::ostringstream pose;
    pose << "cam_pos      = [" << 0.1 * i << ", 1.3, 1.46]';\n"
         << "cam_dir      = [0.0, 0.0, 1.0]';\n"
         << "cam_up       = [0.0, 1.0, 0.0]';\n"
         << "cam_lookat   = [0.0, 0.0, 1.0]';\n"
         << "cam_angle    = 90.000000;\n";
    WriteTextFile(folder / (base.str() + ".txt"), pose.str());
  }
}

}  // namespace reefmap::testing
