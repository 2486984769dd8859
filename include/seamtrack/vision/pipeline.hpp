// The per-frame feature extractor. Construct with the configuration (this
// allocates every buffer), then call process() once per frame from the servo
// thread: it is noexcept, allocates nothing and takes no lock. Frames form a
// sequence: the temporal minimum (20), the tracked region of interest and the
// gross-error gate use the previous frames; reset() forgets them.
// The stages are units of their own (docs/vision.md "Structure"): preprocessing,
// the centre line, a feature method's corner candidates, the joint's locator, the
// tracker; the pipeline runs them in order and triangulates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "seamtrack/common/image.hpp"
#include "seamtrack/geometry/sensor_model.hpp"
#include "seamtrack/geometry/sensor_settings.hpp"
#include "seamtrack/vision/centre_line.hpp"
#include "seamtrack/vision/corner_candidates.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/preprocess.hpp"
#include "seamtrack/vision/result.hpp"
#include "seamtrack/vision/seam_validator.hpp"
#include "seamtrack/vision/settings.hpp"
#include "seamtrack/vision/temporal_minimum.hpp"
#include "seamtrack/vision/tracker.hpp"

namespace cv {
class Mat;
}

namespace seamtrack::vision {

class JointClassifier;

// A view of an 8-bit single-channel cv::Mat (empty view for other types).
common::ImageView view_of(const cv::Mat& m) noexcept;

class Pipeline {
public:
  // Throws seamtrack::Error when the method cannot handle the joint type.
  Pipeline(const VisionSettings& vision, const geometry::SensorSettings& sensor);

  // A result whose buffers are sized for this pipeline (allocates; do it once).
  FrameResult make_result() const;

  void process(const common::ImageView& frame, FrameResult& out) noexcept;
  void process(const cv::Mat& frame, FrameResult& out) noexcept;
  void reset() noexcept;
  // joint: auto: read only `family` from now on (the family taught at a pass's start),
  // or classify every frame again with none. No effect with a configured joint.
  void fix_joint(JointType family) noexcept;

  const VisionSettings& config() const noexcept { return cfg_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

private:
  // A feature method and the joint's locator for its candidates.
  struct Method {
    VisionMethod name = VisionMethod::second_difference;
    std::unique_ptr<CandidateFinder> finder;
    std::unique_ptr<JointLocator> locator;
  };
  static std::unique_ptr<JointLocator> make_locator(JointType joint, const VisionSettings& cfg, int width);
  static Method make_method(VisionMethod name, const VisionSettings& cfg, int width, int height);

  void run(const common::ImageView& f, const RegionOfInterest* roi, FrameResult& out) noexcept;
  bool read_joint(const common::ImageView& f, Method& m, FrameResult& out) noexcept;
  bool triangulate(FrameResult& out) const noexcept;

  VisionSettings cfg_;
  geometry::SensorModel sensor_;
  int width_, height_;

  TemporalMinimum previous_;
  Preprocessor preprocess_;
  CentreLineExtractor centre_line_;
  // Tried in order: `auto` on a V-groove falls back to the geometric centre.
  std::array<Method, 2> methods_;
  JointClassifier* classifier_ = nullptr;  // methods_[0]'s locator with joint: auto
  std::size_t method_count_ = 0;
  CornerCandidates candidates_;
  SeamValidator validator_;
  Tracker tracker_;
};

}  // namespace seamtrack::vision
