// Helpers shared by the simulator tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "seamtrack/sim/renderer.hpp"

namespace seamtrack::sim::testkit {

struct Frame {
  std::vector<std::uint8_t> pixels;
  GroundTruth gt;
  RenderStatus status = RenderStatus::ok;
  int w = 0, h = 0;
  int at(int u, int v) const { return pixels[std::size_t(v) * std::size_t(w) + std::size_t(u)]; }
};

inline Frame render(Renderer& r, const geometry::Pose& pose, std::uint64_t frame = 0) {
  Frame f;
  f.w = r.width();
  f.h = r.height();
  f.pixels.assign(std::size_t(f.w) * std::size_t(f.h), 0);
  f.gt = r.make_ground_truth();
  f.status = r.render(pose, frame, {f.pixels.data(), f.w, f.h, f.w}, f.gt);
  return f;
}

inline Renderer renderer(const std::string& yaml) { return Renderer(parse_scene(yaml, "test-scene")); }

// Sub-pixel peak of a column: Gaussian (log-parabola) fit through the maximum and its neighbours.
inline double column_peak(const Frame& f, int u) {
  int best = 1;
  for (int v = 1; v + 1 < f.h; ++v)
    if (f.at(u, v) > f.at(u, best)) best = v;
  const double a = std::log(std::max(1, f.at(u, best - 1))), b = std::log(f.at(u, best)),
               c = std::log(std::max(1, f.at(u, best + 1)));
  const double den = a - 2 * b + c;
  return den < 0 ? best + 0.5 * (a - c) / den : best;
}

}  // namespace seamtrack::sim::testkit
