// The Mapper property suite on a generated sequence: the room rendered by the generator and
// written as a TUM RGB-D recording (no labels, no classes) maps to the geometry of its labelled
// original with every label-free mapper.

#include <gtest/gtest.h>

#include "core/baselines/mapper_property_suite.h"
#include "reefmap/datasets/sequence_reader.h"
#include "support/label_free.h"
#include "support/temp_dir.h"

namespace reefmap::testing {
namespace {

// The room rendered by the generator, once, and its label-free copies.
const LabelFreeSequences& RenderedRoom() {
  static const TempDir dir;
  static const LabelFreeSequences sequences = WriteLabelFreeSequences(dir.path(), 6);
  return sequences;
}

std::unique_ptr<Mapper> MapWholeSequence(const MapperCase& c, SequenceReader& reader) {
  auto mapper = c.make(reader.info().camera, reader.info().classes);
  std::size_t frames = 0;
  for (ReadResult r = reader.Next(); r.kind != ReadResult::Kind::kEnd; r = reader.Next()) {
    EXPECT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    if (r.kind != ReadResult::Kind::kFrame) continue;
    const IntegrateResult ir = mapper->Integrate(r.frame);
    EXPECT_TRUE(ir.status.ok()) << ir.status.message();
    ++frames;
  }
  EXPECT_EQ(frames, reader.info().num_frames);
  mapper->Finish();
  return mapper;
}

// A TUM RGB-D recording has no labels and no classes: written from a rendered sequence, it must
// give every mapper the geometry of the labelled original, with unknown labels.
TEST_P(LabelFreeMapperTest, TumRecordingWithoutLabelsMapsTheGeometryOfItsLabelledOriginal) {
  const LabelFreeSequences& room = RenderedRoom();
  SequenceReadOptions tum_options;
  tum_options.camera_preset = room.tum_camera.string();
  auto tum = OpenSequence(room.tum, tum_options);
  auto labelled = OpenSequence(room.labelled);
  ASSERT_EQ(tum->info().format, SequenceFormat::kTum);
  ASSERT_TRUE(tum->info().classes.empty());
  ASSERT_FALSE(tum->info().has_labels);
  ASSERT_GE(labelled->info().classes.size(), 2u);
  ASSERT_TRUE(labelled->info().has_labels);
  ASSERT_EQ(tum->info().num_frames, labelled->info().num_frames);
  const PinholeCamera& a = tum->info().camera;
  const PinholeCamera& b = labelled->info().camera;
  ASSERT_TRUE(a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy &&
              a.width == b.width && a.height == b.height);
  const auto from_labelled = MapWholeSequence(GetParam(), *labelled);
  const auto from_tum = MapWholeSequence(GetParam(), *tum);
  ExpectSameGeometryWithoutLabels(*from_labelled, *from_tum, GetParam().fuses_labels);
}

INSTANTIATE_TEST_SUITE_P(LabelFree, LabelFreeMapperTest,
                         ::testing::ValuesIn(LabelFreeMapperCases()), MapperCaseName);

}  // namespace
}  // namespace reefmap::testing
