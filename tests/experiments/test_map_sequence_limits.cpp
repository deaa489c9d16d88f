// The mapping loop's guards (map_sequence.h): the process growing past max_map_memory_gb fails
// the map at the frame where it happened, with a message, instead of the kernel killing the
// process; the bad-frame policy.

#include <gtest/gtest.h>

#include "reefmap/core/resource_limits.h"
#include "reefmap/datasets/sequence_writer.h"
#include "reefmap/experiments/map_sequence.h"
#include "reefmap/experiments/mapper_registry.h"
#include "support/expect_error.h"
#include "support/fixtures.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;
using testing::TempDir;

struct ScopedLimits {
  explicit ScopedLimits(const ResourceLimits& limits) : previous(CurrentResourceLimits()) {
    SetResourceLimits(limits);
  }
  ~ScopedLimits() { SetResourceLimits(previous); }
  ResourceLimits previous;
};

std::unique_ptr<SequenceReader> SmallSequence(const TempDir& dir) {
  SequenceMetadata meta;
  meta.camera = PinholeCamera{40.0, 40.0, 15.5, 11.5, 32, 24};
  meta.classes = testing::TwoClasses();
  SequenceWriter w(dir / "seq", meta);
  for (int i = 0; i < 3; ++i) w.Write(testing::MakeSyntheticFrame(meta.camera, i, 1.0 + i, {0, 1}));
  w.Commit();
  return OpenSequence(dir / "seq");
}

TEST(MapSequenceLimits, GrowingPastTheMemoryLimitFailsTheMapAtThatFrame) {
  TempDir dir;
  auto reader = SmallSequence(dir);
  ASSERT_GT(ResidentMemoryBytes(), 1024u * 1024u) << "this process holds more than 1 MB";
  CreatedMapper created = CreateMapper("voxel", YAML::Node(), YAML::Node(), {dir / "m.yaml", ""},
                                       MapperContext{reader->info().camera, reader->info().classes, 1});
  MapSequenceOptions options;
  options.show_progress = false;
  {
    ResourceLimits low;
    low.max_map_memory_gb = 1.0 / 1024.0;  // 1 MB
    ScopedLimits scope(low);
    ExpectInputError([&] { MapSequence(*reader, *created.mapper, options); },
                     {"frame 0", "max_map_memory_gb", "--limit max_map_memory_gb"});
  }
  CreatedMapper fresh = CreateMapper("voxel", YAML::Node(), YAML::Node(), {dir / "m.yaml", ""},
                                     MapperContext{reader->info().camera, reader->info().classes, 1});
  const MapSequenceResult result = MapSequence(*reader, *fresh.mapper, options);
  EXPECT_EQ(result.frames.size(), 3u);
  EXPECT_TRUE(CheckFramePolicy(result, false).ok());
}

TEST(MapSequenceLimits, TheBadFramePolicy) {
  MapSequenceResult r;
  EXPECT_FALSE(CheckFramePolicy(r, true).ok()) << "no frame: never a map";
  r.frames.resize(4);
  EXPECT_TRUE(CheckFramePolicy(r, false).ok());
  r.bad_frames = 1;
  r.problems = {"bad frame: frame 2 (stamp 0.2): depth/2.png: truncated PNG"};
  const Status refused = CheckFramePolicy(r, false);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("1 of 5 frames"), std::string::npos) << refused.message();
  EXPECT_NE(refused.message().find("depth/2.png"), std::string::npos) << refused.message();
  EXPECT_TRUE(CheckFramePolicy(r, true).ok());
  r.bad_frames = 0;
  r.rejected_frames = 2;  // the mapper's rejections count the same
  EXPECT_FALSE(CheckFramePolicy(r, false).ok());
}

}  // namespace
}  // namespace reefmap
