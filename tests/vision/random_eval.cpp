#include "random_eval.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include <opencv2/core.hpp>

#include "ground_truth_checks.hpp"
#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/vision/pipeline.hpp"

namespace seamtrack::test {

namespace {

// Scene index = (joint slot, condition) * stride + k: per_family stays below it.
constexpr std::uint64_t kIndexStride = 1000000;
constexpr double kReportPx = 1.0;  // verbose: frames whose seam is further off
constexpr int kWorstFrames = 12;   // --centre-line: frames listed as the worst

bool is_negative(sim::JointType j) { return sim::family(j) == "none"; }

// The extractor's family for a simulated joint (none for the negatives, or where the
// extractor has no such family).
std::optional<vision::JointType> vision_joint(sim::JointType j) { return vision::parse_joint_type(sim::family(j)); }

// Every family the extractor reads, for the negatives.
std::vector<vision::JointType> extractor_families() {
  std::vector<vision::JointType> v;
  for (const auto j : sim::kJointTypes)
    if (const auto f = vision_joint(j); f && std::find(v.begin(), v.end(), *f) == v.end()) v.push_back(*f);
  return v;
}

double rel(double measured, double truth) { return (measured - truth) / truth; }

struct Frame {
  cv::Mat image;
  sim::GroundTruth truth;
};

// Renders the scene's single frame.
bool render(const sim::Scene& scene, Frame& f) {
  sim::Renderer renderer(scene);
  f.truth = renderer.make_ground_truth();
  f.image.create(renderer.height(), renderer.width(), CV_8UC1);
  const common::MutableImageView view{f.image.data, f.image.cols, f.image.rows, std::ptrdiff_t(f.image.step)};
  return renderer.render_frame(0, view, f.truth) == sim::RenderStatus::ok;
}

// One frame through one extractor, scored into s.
void score(const Frame& f, const vision::FrameResult& r, Score& s, EvalReport& report, bool verbose,
           const std::string& label) {
  ++s.frames;
  const auto& sp = f.truth.seam_point;
  if (!seam_visible(f.truth)) {
    // A point the camera cannot see (a hidden lap root, a bevel end behind its square
    // face, a dropout) may still be inferred: ok there is right within 1 px, else false.
    if (!r.ok()) return;
    const bool right = sp.defined && sp.in_image && (r.seam.uv - sp.pixel).norm() <= 1.0;
    s.inferred += right;
    s.false_ok += !right;
    if (verbose && !right)
      std::printf("  %s: ok on a frame whose seam is not visible, (%.1f, %.1f)\n", label.c_str(), r.seam.uv.x(),
                  r.seam.uv.y());
    return;
  }
  ++s.visible;
  if (!r.ok()) {
    if (verbose) std::printf("  %s: %s: %s\n", label.c_str(), std::string(to_string(r.status)).c_str(), r.reason);
    return;
  }
  ++s.detected;
  const double e = (r.seam.uv - sp.pixel).norm();
  if (verbose && e > kReportPx)
    std::printf("  %s: seam (%.1f, %.1f) truth (%.1f, %.1f): %.2f px\n", label.c_str(), r.seam.uv.x(), r.seam.uv.y(),
                sp.pixel.x(), sp.pixel.y(), e);
  s.error_px.push_back(e);
  s.within_1px += e <= 1.0;
  s.sum2_mm += (r.seam.xyz - sp.camera).squaredNorm();
  const int decile = std::clamp(int(r.seam.confidence * 10), 0, 9);
  auto& c = report.confidence[decile];
  ++c.first;
  c.second += e <= 1.0;
  auto measure = [&](double truth, double got, double& sum2, int& n, bool relative) {
    if (!std::isfinite(truth)) return;
    if (!std::isfinite(got)) {
      ++s.missing_measure;
      return;
    }
    const double d = relative ? rel(got, truth) : got - truth;
    sum2 += d * d;
    ++n;
  };
  measure(f.truth.gap_mm, r.gap_mm, s.sum2_gap, s.n_gap, false);
  measure(f.truth.mismatch_mm, r.mismatch_mm, s.sum2_mismatch, s.n_mismatch, false);
  if (f.truth.area_mm2 > 0) measure(f.truth.area_mm2, r.area_mm2, s.sum2_area_rel, s.n_area, true);
}

// A frame without a joint (or a stripe) through every family's extractor: none may be ok.
void negatives(const sim::Scene& scene, const Frame& f, const std::vector<vision::JointType>& families,
               const std::string& kind, const std::string& label, bool verbose, EvalReport& report) {
  for (const auto v : families) {
    vision::Pipeline p(still_settings(v, scene), scene.sensor);
    auto r = p.make_result();
    p.process(f.image, r);
    Score& s = report.negatives[{kind, std::string(vision::to_string(v))}];
    ++s.frames;
    s.false_ok += r.ok();
    if (verbose && r.ok())
      std::printf("  %s read as %s at (%.1f, %.1f)\n", label.c_str(), std::string(to_string(v)).c_str(), r.seam.uv.x(),
                  r.seam.uv.y());
  }
}

// The frame through `joint: auto`: the family it names (none for a negative) against the truth.
// readable: the true family's own pipeline read this frame ok within 1 px.
void classify(const sim::Scene& scene, const Frame& f, const std::string& truth, bool visible, bool readable,
              const std::string& label, bool verbose, EvalReport& report) {
  vision::Pipeline p(still_settings(vision::JointType::automatic, scene), scene.sensor);
  auto r = p.make_result();
  p.process(f.image, r);
  auto& c = report.classification[truth];
  const std::string named = r.ok() ? std::string(vision::to_string(r.joint)) : std::string("none");
  if (truth == "none") {
    ++c.frames;
    c.right += named == "none";
    c.wrong += named != "none";
  } else if (visible) {
    ++c.frames;
    c.right += named == truth;
    c.wrong += r.ok() && named != truth;
    c.refused += !r.ok();
    if (readable) {
      ++c.readable;
      c.readable_right += named == truth;
      c.readable_wrong += r.ok() && named != truth;
      c.readable_refused += !r.ok();
    }
  } else {
    return;
  }
  if (r.ok() && named != truth) ++report.confusion[{truth, named}];
  if (verbose && named != truth && (truth == "none" || r.ok()))
    std::printf("  %s: auto named %s\n", label.c_str(), named.c_str());
  else if (verbose && readable && !r.ok())
    std::printf("  %s: auto refused a frame its family reads: %s\n", label.c_str(), r.reason);
}

std::string bin(double x, std::initializer_list<double> edges, const char* unit) {
  char b[48];
  double lo = 0;
  for (double hi : edges) {
    if (x < hi) {
      std::snprintf(b, sizeof b, "%g-%g %s", lo, hi, unit);
      return b;
    }
    lo = hi;
  }
  std::snprintf(b, sizeof b, ">= %g %s", lo, unit);
  return b;
}

}  // namespace

// The extractor as a user runs it on independent stills with a calibrated sensor: the
// stripe's skew measured (docs/calibration.md, step 3b) and, when skewed, the crossings
// centre without Steger (its symmetric ridge point takes a skewed profile's tail; docs/vision.md).
vision::VisionSettings still_settings(vision::JointType joint, const sim::Scene& scene) {
  vision::VisionSettings vc;
  vc.joint = joint;
  vc.roi.enabled = false;
  vc.gating.enabled = false;
  // The lap's edge preparation is the user's to declare, as the family is.
  vc.features.lap_square_edge = scene.joint.type != sim::JointType::lap || scene.joint.edge == sim::LapEdge::square;
  if (scene.optics.skew != 1.0) {
    vc.stripe.centre = vision::StripeCentre::crossings;
    vc.stripe.skew = scene.optics.skew;
    vc.stripe.steger = false;
  }
  return vc;
}

std::optional<sim::JointType> sim_joint_named(std::string_view name) {
  for (const auto j : sim::kJointTypes)
    if (sim::to_string(j) == name) return j;
  return std::nullopt;
}

void Score::add(const Score& o) {
  frames += o.frames, visible += o.visible, detected += o.detected, within_1px += o.within_1px;
  false_ok += o.false_ok, inferred += o.inferred;
  error_px.insert(error_px.end(), o.error_px.begin(), o.error_px.end());
  sum2_mm += o.sum2_mm;
  sum2_gap += o.sum2_gap, sum2_mismatch += o.sum2_mismatch, sum2_area_rel += o.sum2_area_rel;
  n_gap += o.n_gap, n_mismatch += o.n_mismatch, n_area += o.n_area, missing_measure += o.missing_measure;
}

double Score::rms_px() const {
  double s2 = 0;
  for (double e : error_px) s2 += e * e;
  return error_px.empty() ? NAN : std::sqrt(s2 / double(error_px.size()));
}

double Score::p95_px() const {
  if (error_px.empty()) return NAN;
  std::vector<double> e = error_px;
  const auto k = std::size_t(0.95 * double(e.size() - 1));
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(k), e.end());
  return e[k];
}

double Score::max_px() const { return error_px.empty() ? NAN : *std::max_element(error_px.begin(), error_px.end()); }

double Score::rms_mm() const { return error_px.empty() ? NAN : std::sqrt(sum2_mm / double(error_px.size())); }

namespace {

struct Item {
  sim::JointType joint;
  bool disturbed;
  std::uint64_t index;
};

// One scene: rendered, through its family's extractor (or every family for a negative), scored.
void evaluate_scene(const EvalOptions& o, const Item& it, const std::vector<vision::JointType>& families, Frame& f,
                    EvalReport& report) {
  const std::string condition = it.disturbed ? "disturbed" : "clean";
  sim::RandomSceneOptions ro;
  ro.joint = it.joint;
  ro.disturbances = it.disturbed;
  const sim::RandomScene rs = sim::draw_random_scene(o.set_seed, it.index, ro);
  if (!render(rs.scene, f)) return;
  const std::string label = std::string(sim::to_string(it.joint)) + " " + condition + " #" + std::to_string(it.index);
  if (is_negative(it.joint)) {
    negatives(rs.scene, f, families, "no joint", label, o.verbose, report);
    if (o.classify) classify(rs.scene, f, "none", false, false, label, o.verbose, report);
    // The same scene with the laser off: arc, spatter and reflections only.
    sim::Scene dark = rs.scene;
    dark.optics.peak = 0;
    if (render(dark, f)) negatives(dark, f, families, "no stripe", label + " (laser off)", o.verbose, report);
    return;
  }
  const auto family = vision_joint(it.joint);
  if (!family) {
    ++report.unsupported[std::string(sim::to_string(it.joint))];
    return;
  }
  vision::Pipeline p(still_settings(*family, rs.scene), rs.scene.sensor);
  auto r = p.make_result();
  p.process(f.image, r);
  if (o.centre_line) report.centre_line.add(rs.draw, label, score_centre_line(r.centre, f.truth));
  Score one;
  score(f, r, one, report, o.verbose, label);
  report.by_joint[{std::string(sim::to_string(it.joint)), condition}].add(one);
  // Multi-pass is configured, not classified (a pass sequence is a process choice: docs/vision.md).
  if (o.classify && *family != vision::JointType::multi_pass) {
    const bool readable = seam_visible(f.truth) && r.ok() && (r.seam.uv - f.truth.seam_point.pixel).norm() <= 1.0;
    classify(rs.scene, f, std::string(vision::to_string(*family)), seam_visible(f.truth), readable, label, o.verbose,
             report);
  }
  if (!it.disturbed) return;
  report.by_fwhm[bin(rs.draw.fwhm_px, {5, 8, 12.01}, "px")].add(one);
  report.by_tilt[bin(std::abs(rs.draw.tilt_deg), {5, 10, 15.01}, "deg")].add(one);
  const std::string arc =
      rs.draw.arc_intensity <= 0 ? std::string("no arc") : bin(rs.draw.arc_intensity, {300, 600, 1e9}, "grey");
  report.by_arc[arc].add(one);
}

template <class Map>
void add_all(Map& into, const Map& from) {
  for (const auto& [k, v] : from) into[k].add(v);
}

}  // namespace

void EvalReport::add(const EvalReport& o) {
  add_all(by_joint, o.by_joint);
  add_all(by_fwhm, o.by_fwhm);
  add_all(by_tilt, o.by_tilt);
  add_all(by_arc, o.by_arc);
  add_all(negatives, o.negatives);
  for (const auto& [k, n] : o.unsupported) unsupported[k] += n;
  for (const auto& [k, c] : o.classification) {
    auto& m = classification[k];
    m.frames += c.frames, m.right += c.right, m.wrong += c.wrong, m.refused += c.refused;
    m.readable += c.readable, m.readable_right += c.readable_right, m.readable_wrong += c.readable_wrong;
    m.readable_refused += c.readable_refused;
  }
  for (const auto& [k, n] : o.confusion) confusion[k] += n;
  centre_line.add(o.centre_line);
  for (const auto& [k, c] : o.confidence) {
    confidence[k].first += c.first;
    confidence[k].second += c.second;
  }
}

EvalReport evaluate(const EvalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<sim::JointType> joints = o.joints;
  if (joints.empty()) joints.assign(std::begin(sim::kJointTypes), std::end(sim::kJointTypes));
  // Scene indices are fixed by the joint's position in the catalogue, so a subset of
  // joints evaluates the same scenes as the whole set.
  std::vector<Item> items;
  for (const sim::JointType j : joints) {
    const auto slot = std::uint64_t(std::find(std::begin(sim::kJointTypes), std::end(sim::kJointTypes), j) -
                                    std::begin(sim::kJointTypes));
    for (const bool disturbed : {false, true}) {
      if ((disturbed && !o.disturbed) || (!disturbed && !o.clean)) continue;
      for (int k = 0; k < o.per_family; ++k)
        items.push_back({j, disturbed, (slot * 2 + disturbed) * kIndexStride + std::uint64_t(k)});
    }
  }
  const auto families = extractor_families();
  const int threads = std::max(1, o.threads);
  std::vector<EvalReport> parts(static_cast<std::size_t>(threads));
  std::atomic<std::size_t> next{0};
  auto work = [&](EvalReport& part) {
    Frame f;
    for (std::size_t i; (i = next++) < items.size();) evaluate_scene(o, items[i], families, f, part);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, std::ref(parts[std::size_t(t)]));
  work(parts[0]);
  for (auto& t : pool) t.join();
  EvalReport report;
  report.set_seed = o.set_seed;
  report.per_family = o.per_family;
  for (const auto& part : parts) report.add(part);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

namespace {

void header(std::FILE* out, const char* first) {
  std::fprintf(
      out,
      "| %s | frames | visible | detected | ok within 1 px | RMS px | p95 px | max px | RMS mm | inferred | false ok "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n",
      first);
}

void row(std::FILE* out, const std::string& label, const Score& s) {
  std::fprintf(out, "| %s | %d | %d | %.1f %% | %.1f %% | %.3f | %.3f | %.3f | %.4f | %d | %d |\n", label.c_str(),
               s.frames, s.visible, 100 * s.detection(), 100 * s.ok_within_1px(), s.rms_px(), s.p95_px(), s.max_px(),
               s.rms_mm(), s.inferred, s.false_ok);
}

double rms(double sum2, int n) { return n ? std::sqrt(sum2 / n) : NAN; }

}  // namespace

void print_markdown(const EvalReport& rep, std::FILE* out) {
  std::fprintf(out, "Set seed %llu, %d scenes per joint and condition, %.0f s.\n\n",
               static_cast<unsigned long long>(rep.set_seed), rep.per_family, rep.seconds);
  header(out, "joint, condition");
  Score all;
  for (const auto& [key, s] : rep.by_joint) {
    row(out, key.first + ", " + key.second, s);
    all.add(s);
  }
  row(out, "all", all);
  std::fprintf(out,
               "\n| joint, condition | gap RMS mm (n) | mismatch RMS mm (n) | area RMS %% (n) | ok without a "
               "measurement |\n|---|---|---|---|---|\n");
  for (const auto& [key, s] : rep.by_joint)
    std::fprintf(out, "| %s, %s | %.3f (%d) | %.3f (%d) | %.1f (%d) | %d |\n", key.first.c_str(), key.second.c_str(),
                 rms(s.sum2_gap, s.n_gap), s.n_gap, rms(s.sum2_mismatch, s.n_mismatch), s.n_mismatch,
                 100 * rms(s.sum2_area_rel, s.n_area), s.n_area, s.missing_measure);
  std::fprintf(out, "\nDisturbed scenes by stripe FWHM:\n\n");
  header(out, "FWHM");
  for (const auto& [k, s] : rep.by_fwhm) row(out, k, s);
  std::fprintf(out, "\nDisturbed scenes by tilt (|tilt|):\n\n");
  header(out, "tilt");
  for (const auto& [k, s] : rep.by_tilt) row(out, k, s);
  std::fprintf(out, "\nDisturbed scenes by arc intensity:\n\n");
  header(out, "arc");
  for (const auto& [k, s] : rep.by_arc) row(out, k, s);
  std::fprintf(out,
               "\nScenes without a joint (flat plate, raised block) and the same with the laser off, each family "
               "tried:\n\n| scene | family tried | frames | ok (wrong) |\n|---|---|---|---|\n");
  for (const auto& [k, s] : rep.negatives)
    std::fprintf(out, "| %s | %s | %d | %d |\n", k.first.c_str(), k.second.c_str(), s.frames, s.false_ok);
  for (const auto& [k, n] : rep.unsupported)
    std::fprintf(out, "\n%d scenes of %s: no such family in the extractor\n", n, k.c_str());
  if (!rep.classification.empty()) {
    std::fprintf(out,
                 "\n`joint: auto` (visible seams; negatives: every frame):\n\n"
                 "| family | frames | named right | named wrong | refused |\n|---|---|---|---|---|\n");
    Classification total;
    for (const auto& [k, c] : rep.classification) {
      std::fprintf(out, "| %s | %d | %.1f %% | %.1f %% | %.1f %% |\n", k.c_str(), c.frames, 100.0 * c.right / c.frames,
                   100.0 * c.wrong / c.frames, 100.0 * c.refused / c.frames);
      total.frames += c.frames, total.right += c.right, total.wrong += c.wrong, total.refused += c.refused;
    }
    std::fprintf(out, "| all | %d | %.1f %% | %.1f %% | %.1f %% |\n", total.frames, 100.0 * total.right / total.frames,
                 100.0 * total.wrong / total.frames, 100.0 * total.refused / total.frames);
    std::fprintf(out,
                 "\nThe classifier's own error: visible seams the true family's locator reads ok within 1 px:\n\n"
                 "| family | frames | named right | named wrong | refused |\n|---|---|---|---|---|\n");
    Classification t2;
    for (const auto& [k, c] : rep.classification) {
      if (c.readable == 0) continue;
      std::fprintf(out, "| %s | %d | %.1f %% | %.1f %% | %.1f %% |\n", k.c_str(), c.readable,
                   100.0 * c.readable_right / c.readable, 100.0 * c.readable_wrong / c.readable,
                   100.0 * c.readable_refused / c.readable);
      t2.readable += c.readable, t2.readable_right += c.readable_right, t2.readable_wrong += c.readable_wrong;
      t2.readable_refused += c.readable_refused;
    }
    if (t2.readable > 0)
      std::fprintf(out, "| all | %d | %.1f %% | %.1f %% | %.1f %% |\n", t2.readable,
                   100.0 * t2.readable_right / t2.readable, 100.0 * t2.readable_wrong / t2.readable,
                   100.0 * t2.readable_refused / t2.readable);
    if (!rep.confusion.empty()) {
      std::fprintf(out, "\nNamed wrong (truth -> named: frames):");
      for (const auto& [k, n] : rep.confusion)
        std::fprintf(out, " %s -> %s: %d;", k.first.c_str(), k.second.c_str(), n);
      std::fprintf(out, "\n");
    }
  }
  std::fprintf(out,
               "\nSeam confidence against error (ok frames with a visible seam):\n\n"
               "| confidence | ok frames | within 1 px |\n|---|---|---|\n");
  for (const auto& [d, c] : rep.confidence)
    std::fprintf(out, "| %.1f-%.1f | %d | %.1f %% |\n", d / 10.0, (d + 1) / 10.0, c.first,
                 c.first ? 100.0 * c.second / c.first : 0.0);
  if (!rep.centre_line.frames.empty()) rep.centre_line.print(out, kWorstFrames);
}

}  // namespace seamtrack::test
