// The vision extractor on random simulator scenes (sim::random_scene): one still per
// scene, scored against the exact ground truth. Writes the tables of
// docs/results/vision-accuracy.md ("Random scenes"); a small N runs as a test.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "centre_line_score.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::test {

// The evaluation set: no threshold is tuned on it (docs/vision.md, "Tuning and evaluation").
inline constexpr std::uint64_t kEvaluationSeed = 7700;
// The tuning set.
inline constexpr std::uint64_t kTuningSeed = 1;

struct EvalOptions {
  std::uint64_t set_seed = kEvaluationSeed;
  int per_family = 2000;               // scenes per family and condition
  std::vector<sim::JointType> joints;  // empty: the whole catalogue and the negatives
  bool clean = true, disturbed = true;
  bool verbose = false;      // one line per frame that misses
  bool centre_line = false;  // also score the centre line against the truth (CentreLineReport)
  int threads = 1;
  bool classify = true;  // also run `joint: auto` on every scene
};

// Scores of one group of frames.
struct Score {
  int frames = 0;
  int visible = 0;   // the seam is in the image and the stripe lit over the joint
  int detected = 0;  // visible and ok
  int within_1px = 0;
  int inferred = 0;  // ok within 1 px on a frame whose seam is not visible (a hidden root inferred)
  int false_ok = 0;  // ok on a frame with no visible seam (or no joint), and not within 1 px
  std::vector<double> error_px;
  double sum2_mm = 0;
  // Measurements on ok frames where the truth defines them: sums of squared errors.
  double sum2_gap = 0, sum2_mismatch = 0, sum2_area_rel = 0;
  int n_gap = 0, n_mismatch = 0, n_area = 0;
  int missing_measure = 0;  // ok, the truth defines it, the extractor gave none

  void add(const Score& o);
  double detection() const { return visible ? double(detected) / visible : 0; }
  double ok_within_1px() const { return detected ? double(within_1px) / detected : 0; }
  double rms_px() const;
  double p95_px() const;
  double max_px() const;
  double rms_mm() const;
};

// `joint: auto` on one family's frames (visible seams; a negative's every frame).
struct Classification {
  int frames = 0, right = 0, wrong = 0, refused = 0;  // wrong: ok as another family (negatives: ok at all)
  // The classifier's own error: visible seams that the true family's locator reads ok
  // within 1 px (a frame no locator reads cannot be named right).
  int readable = 0, readable_right = 0, readable_wrong = 0, readable_refused = 0;
};

struct EvalReport {
  std::uint64_t set_seed = 0;
  int per_family = 0;
  // Keyed by "<sim joint>" and condition ("clean" / "disturbed").
  std::map<std::pair<std::string, std::string>, Score> by_joint;
  // Disturbed positive scenes binned by the drawn value.
  std::map<std::string, Score> by_fwhm, by_tilt, by_arc;
  // Negatives ("no joint", "no stripe") per vision family tried: only frames and false_ok count.
  std::map<std::pair<std::string, std::string>, Score> negatives;
  // Scenes of a family the extractor does not read.
  std::map<std::string, int> unsupported;
  std::map<std::string, Classification> classification;          // by the truth's family ("none": negatives)
  std::map<std::pair<std::string, std::string>, int> confusion;  // (truth, named) where they differ and auto is ok
  // Calibration of the seam confidence: per decile of confidence, ok frames and those within 1 px.
  std::map<int, std::pair<int, int>> confidence;
  CentreLineReport centre_line;  // with EvalOptions::centre_line
  double seconds = 0;

  void add(const EvalReport& other);
};

// The extractor as the evaluation runs it on a still of `scene` (docs/vision.md,
// "Tuning and evaluation"): the family, ROI and gate off, the sensor's calibrated profile.
vision::VisionSettings still_settings(vision::JointType joint, const sim::Scene& scene);

// A simulated joint type by its scene spelling ("v_groove", ...).
std::optional<sim::JointType> sim_joint_named(std::string_view name);

EvalReport evaluate(const EvalOptions& options);
void print_markdown(const EvalReport& report, std::FILE* out);

}  // namespace seamtrack::test
