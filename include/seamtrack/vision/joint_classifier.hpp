// `vision.joint: auto`: which family of the catalogue the stripe shows, or none. Every
// family's locator reads the same candidates; each reading that passes the validator is
// scored over the one stretch of stripe all of them span (the locators' fit window on
// each side of every reading's features) by the share of its points the family's
// straight pieces explain, less a little per piece (a richer model explains more of
// anything); the best wins by a margin, else the frame is refused (docs/vision.md
// "Automatic classification").
#pragma once

#include <array>
#include <cstddef>
#include <memory>

#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/profile_explainer.hpp"
#include "seamtrack/vision/seam_validator.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

class JointClassifier final : public JointLocator {
public:
  // make: the locator of one family (the pipeline's, so a new family plugs in there).
  using Factory = std::unique_ptr<JointLocator> (*)(JointType, const VisionSettings&, int width);
  JointClassifier(const VisionSettings& config, int width, Factory make);  // allocates

  // out.joint: the family picked, or none (status no_features). Validated: the
  // pipeline does not check the reading again.
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;
  // From now on read only `family` (a pass's, fixed at teach time), or every family
  // again with none (or a family the classifier does not try).
  void fix(JointType family) noexcept;

  // The families tried, in order of simplicity (a tie goes to the earlier).
  static constexpr std::array kFamilies{JointType::fillet, JointType::outside_corner, JointType::butt,
                                        JointType::lap,    JointType::bevel,          JointType::v_groove};

private:
  struct Reading {  // what a locator left in FrameResult, without its buffers
    std::array<Feature, kMaxFeatures> features{};
    std::size_t feature_count = 0;
    Feature seam{};
    double gap_mm = kNaN, width_mm = kNaN, mismatch_mm = kNaN, area_mm2 = kNaN;
    std::array<double, kMaxFeatures + 1> breaks{};  // feature_breaks()
    int break_count = 0;
    double score = 0;       // < 0: no reading
    bool fallback = false;  // counts only when no other reading does
  };
  static void save(const FrameResult& out, Reading& r) noexcept;
  static void restore(const Reading& r, FrameResult& out) noexcept;

  std::array<std::unique_ptr<JointLocator>, kFamilies.size()> locators_;
  std::array<Reading, kFamilies.size()> readings_{};
  SeamValidator validator_;
  ProfileExplainer explainer_;  // the score: over the locators' whole fit window
  double window_px_;
  int fixed_ = -1;  // fix(): the index in kFamilies, -1 none
};

}  // namespace seamtrack::vision
