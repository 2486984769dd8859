// Simulator suite: the cost of one 768x576 frame, clean and with every disturbance.
#include <vector>

#include "seamtrack/sim/renderer.hpp"
#include "suite.hpp"

namespace {
using seamtrack::sim::Renderer;

const char* kAllDisturbances =
    "joint: {type: multi_pass, beads: {count: 2}}\n"
    "optics: {preset: realistic}\n"
    "disturbances: {arc: {}, spatter: {count: 20}, smoke: {}, reflection: {}, dirt: {patches_per_m: 30}, scrap: {at: 20, length: 400}}\n";

void render(benchmark::State& state, const char* yaml) {
  Renderer r(seamtrack::sim::parse_scene(yaml, "bench"));
  std::vector<std::uint8_t> px(std::size_t(r.width()) * std::size_t(r.height()));
  auto gt = r.make_ground_truth();
  const seamtrack::sim::ImageView view{px.data(), r.width(), r.height(), r.width()};
  std::uint64_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r.render_frame(k++ % 200, view, gt));
    benchmark::ClobberMemory();
  }
}
}  // namespace

SEAMTRACK_BENCH_SUITE(sim) {
  benchmark::RegisterBenchmark("Sim/RenderClean768x576", render, "joint: {type: v_groove}\n");
  benchmark::RegisterBenchmark("Sim/RenderAllDisturbances768x576", render, kAllDisturbances);
}
