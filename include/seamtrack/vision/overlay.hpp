// Draws a frame's result for people: search area, stripe centre, main line,
// features and seam point (not for the real-time path).
#pragma once

#include <opencv2/core/mat.hpp>

#include "seamtrack/vision/result.hpp"

namespace seamtrack::vision {

// grey: the 8-bit frame. Returns a BGR image.
cv::Mat draw_overlay(const cv::Mat& grey, const FrameResult& r);

}  // namespace seamtrack::vision
