// Fidelity of the stripe's centre line, whatever the joint: the extractor's per-column
// centres (measured or interpolated) against the simulator's exact per-column centre.
// Used by vision_random_eval --centre-line and by the centre-line tests.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/vision/result.hpp"

namespace seamtrack::test {

struct CentreLineScore {
  static constexpr float kLit = 40;        // a truth column is lit from this peak grey level on
  static constexpr double kOnPx = 1.0;     // a lit column is covered by a centre this close
  static constexpr double kFalsePx = 3.0;  // a centre this far from the whole truth line is a false stripe
  int frames = 0;
  long lit = 0, covered = 0;            // lit truth columns; those with a centre within kOnPx
  long missing = 0;                     // lit truth columns without a centre
  long centres = 0, false_centres = 0;  // centres given; those farther than kFalsePx from the truth line
  std::vector<float> error_px;          // |v - truth| of centres on a truth column

  void add(const CentreLineScore& o);
  double coverage() const { return lit ? double(covered) / double(lit) : 0; }
  double false_rate() const { return centres ? double(false_centres) / double(centres) : 0; }
  double median_px() const;
};

// One frame. Errors are distances to the truth line, the polyline through the truth's
// per-column centres (so a steep stripe's column cut is not penalised for its slope).
CentreLineScore score_centre_line(const vision::CentreLine& line, const sim::GroundTruth& truth);

// Per family and per disturbance (a frame counts under each disturbance it has).
struct CentreLineReport {
  std::map<std::string, CentreLineScore> by_family, by_disturbance, by_fwhm;
  struct Worst {
    std::string label;
    double coverage, false_rate;
  };
  std::vector<Worst> frames;  // every frame, for the worst lists

  void add(const sim::RandomDraw& draw, const std::string& label, const CentreLineScore& one);
  void add(const CentreLineReport& other);
  void print(std::FILE* out, int worst) const;
};

}  // namespace seamtrack::test
