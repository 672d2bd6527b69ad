#include <gtest/gtest.h>

#include <cmath>

#include "roamer/core/radar_geometry.h"

using namespace roamer;

TEST(RadarGeometry, BinMappingAndSign) {
  RadarWaveform w;
  EXPECT_DOUBLE_EQ(w.SpeedOfBin(256), 0.0);
  EXPECT_NEAR(w.SpeedOfBin(256 - 10), -1.69, 1e-12);
  EXPECT_NEAR(w.BinOfSpeed(w.SpeedOfBin(123)), 123.0, 1e-9);
  // Vehicle moving forward at 10 m/s: a static target straight ahead approaches, v_d = -u^T v < 0.
  const Vec3 v_radar(10.0, 0.0, 0.0);
  const double vd = -RadarBearing(0.0, 0.0).dot(v_radar);
  EXPECT_LT(vd, 0.0);
}

TEST(RadarGeometry, PixelCentres) {
  RadarWaveform w;
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(w.PixelAzimuth(0.0, 0), -1.5 * deg, 1e-12);
  EXPECT_NEAR(w.PixelAzimuth(0.0, 3), 1.5 * deg, 1e-12);
  EXPECT_NEAR(w.PixelElevation(0.0, 0), 2.5 * deg, 1e-12);   // top row
  EXPECT_NEAR(w.PixelElevation(0.0, 11), -2.5 * deg, 1e-12); // bottom row
}

TEST(RadarGeometry, SweepCoversRangeBackAndForth) {
  RadarSweep s;
  EXPECT_EQ(s.BeamsPerSweep(), 21);
  EXPECT_NEAR(s.AzimuthOfBeam(0), s.az_min_rad, 1e-12);
  EXPECT_NEAR(s.AzimuthOfBeam(20), s.az_max_rad, 1e-12);
  EXPECT_NEAR(s.AzimuthOfBeam(21), s.AzimuthOfBeam(19), 1e-12);
  EXPECT_NEAR(s.AzimuthOfBeam(40), s.az_min_rad, 1e-12);
}
