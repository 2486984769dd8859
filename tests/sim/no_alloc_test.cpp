// render() runs in the closed loop: it must not allocate after construction.
#include <gtest/gtest.h>

#include "../support/alloc_counter.hpp"
#include "sim_test_util.hpp"

using namespace seamtrack::sim;

TEST(Renderer, RenderDoesNotAllocate) {
  Renderer r = testkit::renderer(
      "joint: {type: multi_pass, beads: {count: 2}}\n"
      "optics: {preset: realistic}\n"
      "disturbances: {arc: {lateral: 5}, spatter: {}, smoke: {}, reflection: {}, dirt: {}, scrap: {at: 20}, "
      "dropout: {count: 3}}\n");
  std::vector<std::uint8_t> px(std::size_t(r.width()) * std::size_t(r.height()));
  auto gt = r.make_ground_truth();
  const seamtrack::common::MutableImageView view{px.data(), r.width(), r.height(), r.width()};
  ASSERT_EQ(r.render_frame(0, view, gt), RenderStatus::ok);
  seamtrack::test::AllocationScope scope;
  for (std::uint64_t k = 1; k < 6; ++k) ASSERT_EQ(r.render_frame(k, view, gt), RenderStatus::ok);
  EXPECT_EQ(scope.count(), 0u);
}

// Nor with any joint of the catalogue (U arcs, fillet gap, lap edges, measurements).
TEST(Renderer, RenderDoesNotAllocateOnAnyJoint) {
  for (const char* joint : {"{type: u_groove, root_gap: 1}", "{type: bevel, square_side: left, root_gap: 2}",
                            "{type: fillet, root_gap: 1, rotation_deg: 10, web_side: right}",
                            "{type: lap, edge: {type: rounded, radius: 1}, upper_side: right}", "{type: butt, gap: 0}",
                            "{type: butt, backing: true}", "{type: outside_corner}"}) {
    Renderer r = testkit::renderer(std::string("joint: ") + joint + "\n");
    std::vector<std::uint8_t> px(std::size_t(r.width()) * std::size_t(r.height()));
    auto gt = r.make_ground_truth();
    const seamtrack::common::MutableImageView view{px.data(), r.width(), r.height(), r.width()};
    ASSERT_EQ(r.render_frame(0, view, gt), RenderStatus::ok);
    seamtrack::test::AllocationScope scope;
    ASSERT_EQ(r.render_frame(1, view, gt), RenderStatus::ok) << joint;
    EXPECT_EQ(scope.count(), 0u) << joint;
  }
}
