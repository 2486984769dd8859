#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "seamtrack/vision/stripe.hpp"

using namespace seamtrack::vision;

namespace {

// A sampled Gaussian stripe cross-section on a background (a hand-made column).
std::vector<std::uint8_t> gaussian_column(int n, double centre, double sigma, double peak, double bg) {
  std::vector<std::uint8_t> c(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    c[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(
        std::lround(bg + peak * std::exp(-0.5 * (i - centre) * (i - centre) / (sigma * sigma))));
  return c;
}

struct Peak {
  float taps[31];
  int radius;
  std::vector<float> scratch = std::vector<float>(200);
  Peak() { radius = gaussian_kernel(1.2, taps); }
  ColumnPeak operator()(const std::vector<std::uint8_t>& c, float t = 60, float bg = 20, int max_width = 40) {
    return find_column_peak(c, c, t, bg, 0.3f, max_width, {taps, static_cast<std::size_t>(2 * radius + 1)}, radius,
                            scratch);
  }
};

}  // namespace

TEST(GaussianKernel, IsNormalisedAndSymmetric) {
  float taps[31];
  const int r = gaussian_kernel(1.2, taps);
  EXPECT_EQ(r, 4);
  double sum = 0;
  for (int k = 0; k <= 2 * r; ++k) sum += taps[k];
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_FLOAT_EQ(taps[0], taps[2 * r]);
  EXPECT_GT(taps[r], taps[r + 1]);
}

TEST(ColumnPeak, SubPixelCentroidOfAGaussianStripe) {
  Peak peak;
  for (double centre : {30.0, 30.25, 30.5, 30.8, 47.37}) {
    const auto p = peak(gaussian_column(100, centre, 1.5, 180, 20));
    ASSERT_TRUE(p.found) << centre;
    EXPECT_NEAR(p.centre, centre, 0.03) << centre;
    EXPECT_NEAR(p.amplitude, 180 * 0.85, 40);  // smoothed peak: lower than the raw one
    // The binary stripe's edges are symmetric about the centre.
    EXPECT_NEAR(0.5 * (p.upper + p.lower), centre, 0.05);
    EXPECT_LT(p.upper, centre);
    EXPECT_GT(p.lower, centre);
  }
}

TEST(ColumnPeak, MainPeakIsTheOneWithTheLargestArea) {
  Peak peak;
  auto c = gaussian_column(120, 80.4, 2.0, 150, 20);
  // A brighter but one-pixel-thin reflection elsewhere.
  c[20] = 250;
  const auto p = peak(c);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.centre, 80.4, 0.05);
}

TEST(ColumnPeak, NothingAboveThresholdIsNotFound) {
  Peak peak;
  const auto p = peak(gaussian_column(50, 25, 1.5, 30, 20));  // peak 50 < threshold 60
  EXPECT_FALSE(p.found);
  EXPECT_FALSE(p.too_wide);
}

TEST(ColumnPeak, GlareWiderThanTheLimitIsRefused) {
  Peak peak;
  std::vector<std::uint8_t> c(100, 20);
  for (int i = 10; i < 80; ++i) c[static_cast<std::size_t>(i)] = 240;
  const auto p = peak(c, 60, 20, 40);
  EXPECT_FALSE(p.found);
  EXPECT_TRUE(p.too_wide);
}

TEST(ColumnPeak, SaturatedPlateauCentreIsItsMiddle) {
  Peak peak;
  std::vector<std::uint8_t> c(60, 10);
  for (int i = 20; i <= 27; ++i) c[static_cast<std::size_t>(i)] = 255;
  c[19] = c[28] = 120;
  const auto p = peak(c, 60, 10);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.centre, 23.5, 0.02);
}

namespace {
CentreLine line_of(const std::vector<float>& v) {
  CentreLine l;
  l.resize(static_cast<int>(v.size()));
  l.first = 0;
  l.last = static_cast<int>(v.size()) - 1;
  for (std::size_t i = 0; i < v.size(); ++i) {
    l.u[i] = static_cast<float>(i);
    l.v[i] = v[i];
    l.state[i] = std::isnan(v[i]) ? CentreState::none : CentreState::measured;
  }
  return l;
}
}  // namespace

TEST(NeighbourCriterion, RejectsAnIsolatedOutlierOnly) {
  std::vector<float> v(20);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 100.f + 0.2f * static_cast<float>(i);
  v[9] = 130.f;
  auto l = line_of(v);
  neighbour_criterion(l, 3, 3.0);
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(l.state[i], i == 9 ? CentreState::rejected : CentreState::measured) << i;
}

// test108's case: a plate piece cut off by a few dim columns, too short for the 10 %
// rule, continues the long line at its height; pieces at another height (a ghost line,
// a reflection) or beyond the bridged gap stay rejected.
TEST(ChainFilter, BridgesAShortPieceOnlyAtTheLongLinesHeightAcrossASmallGap) {
  const float nan = NAN;
  auto piece = [](std::vector<float>& v, int n, float height) {
    v.insert(v.end(), static_cast<std::size_t>(n), height);
  };
  std::vector<float> v;
  piece(v, 300, 100.f);  // long line
  piece(v, 5, nan);
  piece(v, 20, 100.5f);  // same height after a 5-column gap: kept with bridge_gap 10
  piece(v, 5, nan);
  piece(v, 20, 112.f);  // 12 px off the line's height: rejected
  piece(v, 30, nan);
  piece(v, 20, 100.f);  // the line's height, but 30 columns on: rejected with bridge_gap 10
  auto run = [&](int bridge) {
    auto l = line_of(v);
    for (std::size_t i = 0; i < v.size(); ++i) l.lower[i] = 102.f, l.upper[i] = 98.f;  // a 4 px cut
    chain_filter(l, 3.0, 8, 0.1, bridge);
    return l;
  };
  const auto bridged = run(10), plain = run(0);
  EXPECT_EQ(bridged.state[310], CentreState::measured);
  EXPECT_EQ(plain.state[310], CentreState::rejected);
  EXPECT_EQ(bridged.state[335], CentreState::rejected);
  EXPECT_EQ(bridged.state[390], CentreState::rejected);
  EXPECT_EQ(bridged.state[100], CentreState::measured);
}

// chain_from follows the chain filter's links: across a missing column and a gentle
// bend, not across a jump.
TEST(ChainFrom, FollowsTheLinksAndStopsAtAJump) {
  const float nan = NAN;
  auto l = line_of({10, 10.5f, nan, 11.5f, 12, 13, 14, 30, 30.5f, 31});
  for (std::size_t i = 0; i < l.v.size(); ++i) l.lower[i] = l.v[i] + 1.f, l.upper[i] = l.v[i] - 1.f;
  int end = -1;
  EXPECT_EQ(chain_from(l, 0, 3.0, end), 6);
  EXPECT_EQ(end, 6);
  EXPECT_EQ(chain_from(l, 7, 3.0, end), 3);
  EXPECT_EQ(end, 9);
}

TEST(InterpolateGaps, FillsShortGapsAndKeepsLongOnes) {
  const float nan = NAN;
  auto l = line_of({10, 11, nan, nan, 14, 15, nan, nan, nan, nan, nan, nan, nan, 23});
  interpolate_gaps(l, 3);
  EXPECT_EQ(l.state[2], CentreState::interpolated);
  EXPECT_FLOAT_EQ(l.v[2], 12.f);
  EXPECT_FLOAT_EQ(l.v[3], 13.f);
  for (int i = 6; i <= 12; ++i) EXPECT_EQ(l.state[static_cast<std::size_t>(i)], CentreState::none) << i;
}

TEST(Steger, RidgePointOfASlantedGaussianLine) {
  // A bright line v = 20.3 + 0.5 (u - 20), Gaussian cross-section sigma 2 along its normal.
  const int w = 41, h = 41;
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w * h));
  const double s = 0.5, k = 1 / std::sqrt(1 + s * s);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double d = ((y - 20.3) - s * (x - 20)) * k;
      img[static_cast<std::size_t>(y * w + x)] =
          static_cast<std::uint8_t>(std::lround(20 + 200 * std::exp(-0.5 * d * d / 4)));
    }
  RidgePoint p;
  ASSERT_TRUE(steger_point(img.data(), w, w, h, 20, 20, 2.0, p));
  // On the line within quantisation, and found by moving along the normal.
  EXPECT_NEAR((p.v - 20.3) - s * (p.u - 20), 0, 0.03);
  EXPECT_GT(p.strength, 0);
  // A dark image has no ridge.
  std::vector<std::uint8_t> flat(static_cast<std::size_t>(w * h), 50);
  EXPECT_FALSE(steger_point(flat.data(), w, w, h, 20, 20, 2.0, p));
}

TEST(ColumnPeak, DetectsOnTheMinimumButMeasuresTheCurrentFrame) {
  Peak peak;
  // The minimum of two frames of a stripe moving by 1 px sits half-way; the centre
  // must come from the current frame.
  const auto now = gaussian_column(80, 40.6, 1.5, 180, 20), before = gaussian_column(80, 39.6, 1.5, 180, 20);
  std::vector<std::uint8_t> mn(80);
  for (std::size_t i = 0; i < 80; ++i) mn[i] = std::min(now[i], before[i]);
  const auto p = find_column_peak(mn, now, 60, 20, 0.3f, 40, {peak.taps, static_cast<std::size_t>(2 * peak.radius + 1)},
                                  peak.radius, peak.scratch);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.centre, 40.6, 0.03);
}

// A split-Gaussian cross-section (sigma above the mode, skew x sigma below it, as the
// realistic optics draw it), clipped at 255: the centroid is pulled towards the tail,
// the skew-corrected crossings find the mode, saturated or not.
TEST(FindColumnPeak, CrossingsFindTheModeOfASkewedStripe) {
  Peak p;
  for (const double peak : {150.0, 400.0}) {
    for (const double mode : {30.0, 30.25, 30.5, 30.75}) {
      std::vector<std::uint8_t> c(80);
      for (int i = 0; i < 80; ++i) {
        const double s = i < mode ? 1.5 : 1.5 * 1.7, d = (i - mode) / s;
        c[static_cast<std::size_t>(i)] =
            static_cast<std::uint8_t>(std::lround(std::min(255.0, 20 + peak * std::exp(-0.5 * d * d))));
      }
      const auto taps = std::span<const float>(p.taps, static_cast<std::size_t>(2 * p.radius + 1));
      const ColumnPeak centroid = find_column_peak(c, c, 60, 20, 0.3f, 40, taps, p.radius, p.scratch);
      const ColumnPeak crossings =
          find_column_peak(c, c, 60, 20, 0.5f, 40, taps, p.radius, p.scratch, CentreMode::crossings, 1.7f);
      ASSERT_TRUE(centroid.found && crossings.found);
      EXPECT_GT(centroid.centre - mode, 0.4) << peak << " " << mode;
      EXPECT_NEAR(crossings.centre, mode, 0.1) << peak << " " << mode;
      // skew 1: the chord's midpoint, pulled like any symmetric estimator.
      const ColumnPeak mid =
          find_column_peak(c, c, 60, 20, 0.5f, 40, taps, p.radius, p.scratch, CentreMode::crossings, 1.0f);
      EXPECT_GT(mid.centre - mode, 0.3);
      EXPECT_FLOAT_EQ(crossings.upper, centroid.upper);  // the binary edges do not depend on the centre mode
    }
  }
}

TEST(ColumnSkew, IsTheSigmaRatioOfASplitGaussianSaturatedOrNot) {
  const float one = 1;
  std::vector<float> scratch(80);
  for (const double skew : {0.7, 1.0, 1.7, 2.5}) {
    for (const double peak : {150.0, 400.0}) {
      for (const double mode : {30.0, 30.25, 30.5, 30.75}) {
        std::vector<std::uint8_t> c(80);
        for (int i = 0; i < 80; ++i) {
          const double s = i < mode ? 2.0 : 2.0 * skew, d = (i - mode) / s;
          c[static_cast<std::size_t>(i)] =
              static_cast<std::uint8_t>(std::lround(std::min(255.0, 20 + peak * std::exp(-0.5 * d * d))));
        }
        float measured = 0;
        ASSERT_TRUE(column_skew(c, 30, 20, 0.8f, 0.3f, {&one, 1}, 0, scratch, measured));
        // 8-bit rounding on a 1.4 ... 5 px flank: a few per cent per column.
        EXPECT_NEAR(measured, skew, 0.06 * skew) << skew << " " << peak << " " << mode;
      }
    }
  }
  // A flank cut by the profile's end: no value.
  std::vector<std::uint8_t> cut(20, 20);
  for (int i = 0; i < 20; ++i)
    cut[static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(std::lround(20 + 200 * std::exp(-0.5 * (i - 2) * (i - 2) / 9.0)));
  float measured = 0;
  EXPECT_FALSE(column_skew(cut, 2, 20, 0.8f, 0.3f, {&one, 1}, 0, scratch, measured));
}
