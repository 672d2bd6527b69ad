// The radar driver's point-cloud source on a simulated fixture dataset: every scan once, in
// order, at the model's rate; offsets and limits as for beams; a bad folder is an error.
#include <gtest/gtest.h>

#include "beam_source.h"
#include "roamer/dataset/dataset.h"

namespace roamer::radar_driver {
namespace {

const std::string kDataset = std::string(ROAMER_BINARY_DIR) + "/datasets/default_s1";

TEST(PointCloudSource, ReplaysEveryScanOfASimulatedDatasetInOrder) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kPointCloud;
  p.dataset_dir = kDataset;
  p.rate_factor = 0.0;
  auto s = PointCloudSource::Open(p);
  ASSERT_TRUE(s) << s.reason;
  auto ds = dataset::OpenDataset(kDataset);
  ASSERT_TRUE(ds);
  // 10 Hz over the drive, scan 0 at the drive start.
  EXPECT_EQ((*s)->scan_count(), static_cast<size_t>(ds->duration_s() * 10.0 + 1e-9) + 1);
  RadarPointCloud c;
  size_t n = 0, points = 0;
  int64_t last = 0;
  while ((*s)->Poll(&c, 10) == PollResult::kBeam) {
    if (n == 0) {
      EXPECT_EQ(c.stamp_ns, ds->t0_ns());
    }
    EXPECT_GT(c.stamp_ns, last);
    last = c.stamp_ns;
    points += c.points.size();
    ++n;
  }
  EXPECT_EQ(n, (*s)->scan_count());
  EXPECT_GT(points, 10 * n);  // a populated scene, not empty scans
}

TEST(PointCloudSource, OffsetAndLimit) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kPointCloud;
  p.dataset_dir = kDataset;
  p.rate_factor = 0.0;
  p.start_offset_s = 10.0;
  p.max_beams = 5;
  auto s = PointCloudSource::Open(p);
  ASSERT_TRUE(s) << s.reason;
  RadarPointCloud c;
  size_t n = 0;
  while ((*s)->Poll(&c, 10) == PollResult::kBeam) {
    if (n == 0) {
      EXPECT_EQ(c.seq, 100u);
    }
    ++n;
  }
  EXPECT_EQ(n, 5u);
}

TEST(PointCloudSource, MissingDatasetIsAnError) {
  radar::RadarSourceParams p;
  p.kind = radar::BeamSourceKind::kPointCloud;
  p.dataset_dir = kDataset + "_missing";
  auto s = PointCloudSource::Open(p);
  ASSERT_FALSE(s);
  EXPECT_NE(s.reason.find("manifest"), std::string::npos) << s.reason;
  EXPECT_FALSE(OpenBeamSource(p, RadarWaveform{}));  // not a beam source
}

}  // namespace
}  // namespace roamer::radar_driver
