// One JSON line per image for seam-extract (not for the real-time path).
#pragma once

#include <string>

#include "seamtrack/vision/result.hpp"

namespace seamtrack::vision {

// {"image", "ok", "error", "method", "joint", "features", "seam", "gap_mm", "width_mm", "mismatch_mm", "area_mm2",
// "time_us"}
std::string to_json_line(const std::string& image, const FrameResult& r);
// A per-image error (unreadable file, wrong size) in the same shape.
std::string error_json_line(const std::string& image, const std::string& error);

}  // namespace seamtrack::vision
