// OctoMap's per-frame ray update is checked before it runs: a frame whose rays would pass more
// cells than the map memory limit allows, or reach beyond the octree's 16-bit key range, is
// rejected with a message naming the frame (instead of an abort inside the update's parallel
// loop, or one warning per point); the map is unchanged.

#include <gtest/gtest.h>

#include "plane_scene.h"
#include "reefmap/core/baselines/octomap_mapper.h"
#include "reefmap/core/resource_limits.h"

namespace reefmap {
namespace {

using testing::PlaneCamera;
using testing::PlaneFrame;

// Restores the process-wide limits a test changes.
struct ScopedLimits {
  explicit ScopedLimits(const ResourceLimits& limits) : previous(CurrentResourceLimits()) {
    SetResourceLimits(limits);
  }
  ~ScopedLimits() { SetResourceLimits(previous); }
  ResourceLimits previous;
};

TEST(OctoMapLimits, AFrameWhoseRaysExceedTheMemoryLimitIsRejectedBeforeTheUpdate) {
  const PinholeCamera camera = PlaneCamera();
  OctoMapMapperOptions options;
  options.resolution_m = 0.01;
  // 64x48 rays of about 1 m through 1 cm cells: ~3.1e5 cells, ~15 MB of keys.
  const Frame frame = PlaneFrame(camera, 0, false);
  double cells = 0.0;  // the reference count, pixel by pixel
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const float d = frame.depth_m.at<float>(v, u);
      if (d > 0.0f) cells += std::ceil(camera.BackProject(u, v, d).norm() / options.resolution_m) + 1.0;
    }
  }
  {
    ResourceLimits low;
    low.max_map_memory_gb = 0.5 * cells * 48.0 / (1024.0 * 1024.0 * 1024.0);
    ScopedLimits scope(low);
    OctoMapMapper mapper(camera, ClassList(), options);
    const IntegrateResult r = mapper.Integrate(frame);
    ASSERT_FALSE(r.status.ok());
    EXPECT_NE(r.status.message().find("frame 0"), std::string::npos) << r.status.message();
    EXPECT_NE(r.status.message().find("max_map_memory_gb"), std::string::npos) << r.status.message();
    EXPECT_EQ(mapper.Stats().num_elements, 0u);
    EXPECT_EQ(mapper.Stats().frames_rejected, 1u);
  }
  ResourceLimits enough;
  enough.max_map_memory_gb = 2.0 * cells * 48.0 / (1024.0 * 1024.0 * 1024.0);
  ScopedLimits scope(enough);
  OctoMapMapper mapper(camera, ClassList(), options);
  EXPECT_TRUE(mapper.Integrate(frame).status.ok());
  EXPECT_GT(mapper.Stats().num_elements, 0u);
}

TEST(OctoMapLimits, AFrameBeyondTheKeyRangeIsRejectedNamingIt) {
  const PinholeCamera camera = PlaneCamera();
  OctoMapMapperOptions options;
  options.resolution_m = 0.05;  // keys reach ±32768 × 5 cm = ±1638.4 m
  OctoMapMapper mapper(camera, ClassList(), options);
  Frame far = PlaneFrame(camera, 3, false);
  far.T_W_C.translation().x() += 2000.0;
  IntegrateResult r = mapper.Integrate(far);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("frame 3"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("key range"), std::string::npos) << r.status.message();
  // The camera inside the range, its depth reaching out of it.
  Frame edge = PlaneFrame(camera, 4, false);
  edge.T_W_C.translation().x() += 1638.0;
  r = mapper.Integrate(edge);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("depth reaches"), std::string::npos) << r.status.message();
  EXPECT_EQ(mapper.Stats().num_elements, 0u);
  // Well inside: mapped.
  EXPECT_TRUE(mapper.Integrate(PlaneFrame(camera, 5, false)).status.ok());
  EXPECT_GT(mapper.Stats().num_elements, 0u);
}

}  // namespace
}  // namespace reefmap
