// seam-extract --config C.yaml [--method M] [--joint J] [--sequence] [--overlay DIR] IMAGE...
// Runs the feature extractor on each image as a still of its own (the pipeline reset
// before each: no temporal minimum, ROI or gate carried over), or with --sequence on
// the images in order as the frames of one pass, and prints one JSON object per image,
// one per line.
// seam-extract --config C.yaml --measure-profile IMAGE...: instead, measures the
// stripe's skew on the columns the extractor found (docs/vision.md) and prints it
// with a `stripe: {skew: X}` config line.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

// GCC 12 reports a false -Wnull-dereference inside CLI11 (CLI::detail::split) at -O2.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seamtrack/config/config.hpp"
#include "seamtrack/vision/overlay.hpp"
#include "seamtrack/vision/pipeline.hpp"
#include "seamtrack/vision/report.hpp"
#include "seamtrack/vision/stripe_profile.hpp"

namespace {

// An 8-bit grey frame, or an error text.
std::string read_grey(const std::string& path, cv::Mat& grey) {
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) return "cannot read image (missing, or not a PNG/BMP OpenCV can decode)";
  if (img.depth() != CV_8U) return "not an 8-bit image (depth " + std::to_string(8 * img.elemSize1()) + " bit)";
  switch (img.channels()) {
    case 1: grey = img; break;
    case 3: cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(img, grey, cv::COLOR_BGRA2GRAY); break;
    default: return "unsupported channel count " + std::to_string(img.channels());
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seam-extract: laser-stripe seam features, one JSON line per image"};
  std::string config_path, method_name, joint_name, overlay_dir;
  int overlay_width = 0;
  bool measure_profile = false, sequence = false;
  std::vector<std::string> images;
  app.add_option("--config", config_path, "seamtrack YAML configuration (sensor and vision sections)")->required();
  app.add_option("--method", method_name, "second-difference | geometric-centre | auto (overrides vision.method)");
  app.add_option(
      "--joint", joint_name,
      "v-groove | butt | lap | fillet | multi-pass | auto (overrides vision.joint; auto: classified per image)");
  app.add_flag("--sequence", sequence,
               "the images are the frames of one pass, in order (temporal minimum, ROI, gate); default: independent");
  app.add_option("--overlay", overlay_dir, "write each frame with stripe centre, main line and features here");
  app.add_option("--overlay-width", overlay_width, "downscale overlays to at most this width (0: full size)");
  app.add_flag(
      "--measure-profile", measure_profile,
      "print the stripe's measured skew (+v over -v side width, 0.8/0.3 level crossings) instead of JSON lines");
  app.add_option("images", images, "8-bit PNG/BMP frames")->required();
  CLI11_PARSE(app, argc, argv);

  seamtrack::config::Config cfg;
  try {
    cfg = seamtrack::config::load_config(config_path);
  } catch (const seamtrack::Error& e) {
    std::fprintf(stderr, "seam-extract: %s\n", e.what());
    return 2;
  }
  if (!method_name.empty()) {
    const auto m = seamtrack::vision::parse_vision_method(method_name);
    if (!m) {
      std::fprintf(stderr, "seam-extract: --method: '%s' is not second-difference, geometric-centre or auto\n",
                   method_name.c_str());
      return 2;
    }
    cfg.vision.method = *m;
  }
  if (!joint_name.empty()) {
    const auto j = seamtrack::vision::parse_joint_type(joint_name);
    if (!j) {
      std::fprintf(stderr, "seam-extract: --joint: '%s' is not v-groove, butt, lap, fillet, multi-pass or auto\n",
                   joint_name.c_str());
      return 2;
    }
    cfg.vision.joint = *j;
  }
  if (!overlay_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(overlay_dir, ec);
    if (ec) {
      std::fprintf(stderr, "seam-extract: --overlay %s: %s\n", overlay_dir.c_str(), ec.message().c_str());
      return 2;
    }
  }
  try {
    seamtrack::vision::Pipeline pipeline(cfg.vision, cfg.sensor);
    seamtrack::vision::FrameResult result = pipeline.make_result();
    seamtrack::vision::StripeProfileMeter meter(0);  // the raw profile: smoothing pulls the ratio towards 1
    for (const auto& path : images) {
      cv::Mat grey;
      std::string err = read_grey(path, grey);
      if (err.empty() && (grey.cols != pipeline.width() || grey.rows != pipeline.height()))
        err = "image is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
              ", the configured sensor is " + std::to_string(pipeline.width()) + "x" +
              std::to_string(pipeline.height());
      if (!err.empty()) {
        if (measure_profile)
          std::fprintf(stderr, "seam-extract: %s: %s\n", path.c_str(), err.c_str());
        else
          std::cout << seamtrack::vision::error_json_line(path, err) << '\n';
        continue;
      }
      if (!grey.isContinuous()) grey = grey.clone();
      if (!sequence) pipeline.reset();  // a still: nothing of the previous image carries over
      pipeline.process(grey, result);
      if (measure_profile) {
        meter.add(seamtrack::vision::view_of(grey), result);
        continue;
      }
      std::cout << seamtrack::vision::to_json_line(path, result) << '\n';
      if (!overlay_dir.empty()) {
        cv::Mat ov = seamtrack::vision::draw_overlay(grey, result);
        if (overlay_width > 0 && ov.cols > overlay_width)
          cv::resize(ov, ov, {overlay_width, ov.rows * overlay_width / ov.cols}, 0, 0, cv::INTER_AREA);
        const auto out = std::filesystem::path(overlay_dir) / (std::filesystem::path(path).stem().string() + ".png");
        if (!cv::imwrite(out.string(), ov)) std::fprintf(stderr, "seam-extract: cannot write %s\n", out.c_str());
      }
    }
    if (measure_profile) {
      const auto sk = meter.summary();
      if (sk.columns == 0) {
        std::fprintf(stderr, "seam-extract: --measure-profile: no stripe column could be measured\n");
        return 1;
      }
      std::printf("skew %.3f spread %.3f columns %d frames %d of %zu\n", sk.median, sk.spread, sk.columns, sk.frames,
                  images.size());
      std::printf("stripe: {skew: %.2f}\n", sk.median);
    }
  } catch (const seamtrack::Error& e) {
    std::fprintf(stderr, "seam-extract: %s\n", e.what());
    return 2;
  }
  std::cout.flush();
  return 0;
}
