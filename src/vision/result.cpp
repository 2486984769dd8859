#include "seamtrack/vision/result.hpp"

namespace seamtrack::vision {

std::string_view to_string(FeatureName n) noexcept {
  switch (n) {
    case FeatureName::left_edge: return "left_edge";
    case FeatureName::right_edge: return "right_edge";
    case FeatureName::root: return "root";
    case FeatureName::edge: return "edge";
    case FeatureName::centre: return "centre";
  }
  return "?";
}

std::string_view to_string(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::bad_frame: return "bad_frame";
    case Status::no_stripe: return "no_stripe";
    case Status::no_features: return "no_features";
    case Status::gated: return "gated";
    case Status::unvetted: return "unvetted";
    case Status::triangulation_failed: return "triangulation_failed";
  }
  return "?";
}

const Feature* FrameResult::find(FeatureName n) const noexcept {
  for (std::size_t i = 0; i < feature_count; ++i)
    if (features[i].name == n) return &features[i];
  return nullptr;
}

}  // namespace seamtrack::vision
