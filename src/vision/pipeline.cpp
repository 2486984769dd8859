#include "seamtrack/vision/pipeline.hpp"

#include <chrono>

#include <opencv2/core/mat.hpp>

#include "seamtrack/common/error.hpp"
#include "seamtrack/vision/bevel_locator.hpp"
#include "seamtrack/vision/butt_locator.hpp"
#include "seamtrack/vision/fillet_locator.hpp"
#include "seamtrack/vision/geometric_centre.hpp"
#include "seamtrack/vision/joint_classifier.hpp"
#include "seamtrack/vision/lap_locator.hpp"
#include "seamtrack/vision/multi_pass_locator.hpp"
#include "seamtrack/vision/outside_corner_locator.hpp"
#include "seamtrack/vision/second_difference.hpp"
#include "seamtrack/vision/v_groove_locator.hpp"

namespace seamtrack::vision {

common::ImageView view_of(const cv::Mat& m) noexcept {
  if (m.empty() || m.type() != CV_8UC1 || m.dims != 2) return {};
  return {m.ptr<std::uint8_t>(0), m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step[0])};
}

std::unique_ptr<JointLocator> Pipeline::make_locator(JointType joint, const VisionSettings& cfg, int width) {
  const bool centre = cfg.method == VisionMethod::geometric_centre;
  switch (joint) {
    case JointType::v_groove:
      if (centre) return std::make_unique<VGrooveBorderLocator>(cfg, width);
      return std::make_unique<VGrooveLocator>(cfg, width);
    case JointType::multi_pass: return std::make_unique<MultiPassLocator>(cfg, width);
    case JointType::butt: return std::make_unique<ButtLocator>(cfg, width);
    case JointType::lap: return std::make_unique<LapLocator>(cfg, width);
    case JointType::fillet: return std::make_unique<FilletLocator>(cfg, width);
    case JointType::outside_corner: return std::make_unique<OutsideCornerLocator>(cfg, width);
    case JointType::bevel: return std::make_unique<BevelLocator>(cfg, width);
    case JointType::automatic: return std::make_unique<JointClassifier>(cfg, width, &Pipeline::make_locator);
    case JointType::none: break;
  }
  throw Error("vision: joint 'none' is a result, not a joint to look for");
}

Pipeline::Method Pipeline::make_method(VisionMethod name, const VisionSettings& cfg, int width, int height) {
  Method m;
  m.name = name;
  VisionSettings for_method = cfg;
  for_method.method = name;
  if (name == VisionMethod::geometric_centre)
    m.finder = std::make_unique<GeometricCentreFinder>(cfg.features, width, height);
  else
    m.finder = std::make_unique<SecondDifferenceFinder>(cfg.features, width, height);
  m.locator = make_locator(cfg.joint, for_method, width);
  return m;
}

Pipeline::Pipeline(const VisionSettings& vision, const geometry::SensorSettings& sensor)
    : cfg_(vision),
      sensor_(sensor.model()),
      width_(sensor.width),
      height_(sensor.height),
      previous_(vision.preprocess.temporal_min, sensor.width, sensor.height),
      preprocess_(vision.preprocess, sensor.width, sensor.height),
      centre_line_(vision, sensor.width, sensor.height),
      validator_(vision, sensor.width),
      tracker_(vision.roi, vision.gating, sensor.width, sensor.height) {
  if (cfg_.method == VisionMethod::geometric_centre &&
      !(cfg_.joint == JointType::v_groove || cfg_.joint == JointType::multi_pass))
    throw Error("vision: the geometric-centre method (§5) handles v-groove and multi-pass joints only, not " +
                std::string(to_string(cfg_.joint)));
  if (cfg_.method == VisionMethod::second_difference && cfg_.joint == JointType::multi_pass)
    throw Error("vision: multi-pass joints need the geometric-centre method (§5.2): use it or auto");
  VisionMethod first = cfg_.method;
  if (first == VisionMethod::automatic)
    first = cfg_.joint == JointType::multi_pass ? VisionMethod::geometric_centre : VisionMethod::second_difference;
  methods_[method_count_++] = make_method(first, cfg_, width_, height_);
  if (cfg_.joint == JointType::automatic) classifier_ = dynamic_cast<JointClassifier*>(methods_[0].locator.get());
  // auto: a V-groove the corner method could not read may still have a clear groove area.
  if (cfg_.method == VisionMethod::automatic && cfg_.joint == JointType::v_groove)
    methods_[method_count_++] = make_method(VisionMethod::geometric_centre, cfg_, width_, height_);
}

FrameResult Pipeline::make_result() const {
  FrameResult r;
  r.centre.resize(width_);
  return r;
}

void Pipeline::fix_joint(JointType family) noexcept {
  if (classifier_) classifier_->fix(family);
}

void Pipeline::reset() noexcept {
  previous_.reset();
  tracker_.reset();
}

void Pipeline::process(const cv::Mat& frame, FrameResult& out) noexcept { process(view_of(frame), out); }

void Pipeline::process(const common::ImageView& f, FrameResult& out) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  out.feature_count = 0;
  out.gate_jump_px = 0;
  out.roi_used = out.roi_fallback = false;
  const auto w = static_cast<std::size_t>(width_);
  if (!f.data || f.width != width_ || f.height != height_ || f.stride < f.width || out.centre.state.size() != w) {
    out.status = Status::bad_frame;
    out.reason = !f.data ? "not an 8-bit single-channel image"
                         : (out.centre.state.size() != w ? "result not made by this pipeline"
                                                         : "image size differs from the configured sensor");
    out.has_main_line = false;
    out.time_us = 0;
    return;
  }
  const RegionOfInterest* roi = tracker_.roi();
  // Under arc light a frame without a previous one to take the minimum (20) with can
  // hold spatter or glow where the stripe should be: nothing to vet it against.
  const bool vetted = !cfg_.preprocess.arc_light || previous_.has_previous();
  out.stage_us = {};
  run(f, roi, out);
  if (roi && (out.status == Status::no_stripe || out.status == Status::no_features)) {
    run(f, nullptr, out);  // the ROI lost the stripe: search the whole frame
    out.roi_fallback = true;
  }
  out.roi_used = roi != nullptr;
  if (out.status == Status::ok && !vetted) {
    out.status = Status::unvetted;
    out.reason = "arc light and no previous frame for the temporal minimum (first frame after reset)";
    out.feature_count = 0;
  } else if (out.status == Status::ok) {
    tracker_.gate(out);
  }
  if (!out.ok()) out.feature_count = 0;  // a refused reading reports no feature
  tracker_.update_roi(out);
  // Only the rows the next frame will search: the ROI band, or everything.
  if (const RegionOfInterest* next = tracker_.roi())
    previous_.remember(f, next->box.y0, next->box.y1);
  else
    previous_.remember(f, 0, height_ - 1);
  out.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

void Pipeline::run(const common::ImageView& f, const RegionOfInterest* roi, FrameResult& out) noexcept {
  out.status = Status::ok;
  out.reason = "";
  out.feature_count = 0;
  out.has_main_line = false;
  out.gap_mm = out.width_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  out.joint = cfg_.joint;
  using Clock = std::chrono::steady_clock;
  auto t = Clock::now();
  auto lap = [&](int stage) {
    const auto now = Clock::now();
    out.stage_us[stage] += std::chrono::duration<double, std::micro>(now - t).count();
    t = now;
  };
  const bool pre = preprocess_.run(f, previous_, roi, out);
  lap(0);
  if (!pre) return;
  const bool centre = centre_line_.run(f, previous_, preprocess_, roi, out);
  lap(1);
  if (!centre) return;
  struct Lap {  // features, on every return path
    decltype(lap)& l;
    ~Lap() { l(2); }
  } feature_lap{lap};
  out.method = methods_[0].name;
  if (read_joint(f, methods_[0], out)) return;
  if (method_count_ < 2) return;
  // The fallback's failure is not reported: the first method's is.
  const Status s = out.status;
  const char* r = out.reason;
  out.status = Status::ok;
  out.method = methods_[1].name;
  if (read_joint(f, methods_[1], out)) return;
  out.status = s, out.reason = r, out.method = methods_[0].name;
}

// The method's candidates, the joint's features from them, then 3-D.
bool Pipeline::read_joint(const common::ImageView& f, Method& m, FrameResult& out) noexcept {
  const StripePoints& points = centre_line_.points();
  if (!m.finder->find(points, candidates_, out)) return false;
  out.feature_count = 0;
  const LocatorInput in{f, sensor_, points.measured, candidates_, preprocess_.background()};
  if (!m.locator->locate(in, out)) return false;
  // The classifier validated the family it picked.
  if (cfg_.joint != JointType::automatic && !validator_.check(in, cfg_.joint, out)) return false;
  return triangulate(out);
}

bool Pipeline::triangulate(FrameResult& out) const noexcept {
  for (std::size_t i = 0; i < out.feature_count; ++i) {
    const auto hit = sensor_.pixel_to_camera(out.features[i].uv);
    if (!hit) {
      out.status = Status::triangulation_failed, out.reason = "a feature's ray misses the laser plane";
      return false;
    }
    out.features[i].xyz = hit.point;
  }
  const auto hit = sensor_.pixel_to_camera(out.seam.uv);
  if (!hit) {
    out.status = Status::triangulation_failed, out.reason = "the seam point's ray misses the laser plane";
    return false;
  }
  out.seam.xyz = hit.point;
  out.seam.name = out.feature_count ? out.features[out.feature_count - 1].name : FeatureName::root;
  out.status = Status::ok;
  return true;
}

}  // namespace seamtrack::vision
