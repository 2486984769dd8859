// The per-frame feature extractor. Construct with the configuration (this
// allocates every buffer), then call process() once per frame from the servo
// thread: it is noexcept, allocates nothing and takes no lock. Frames form a
// sequence: the temporal minimum (20), the tracked region of interest and the
// gross-error gate use the previous frames; reset() forgets them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "seamtrack/config/sensor_config.hpp"
#include "seamtrack/config/vision_config.hpp"
#include "seamtrack/geometry/sensor_model.hpp"
#include "seamtrack/vision/result.hpp"

namespace cv {
class Mat;
}

namespace seamtrack::vision {

// 8-bit grey pixels, row-major, `stride` bytes between rows (no ownership).
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0;
  std::size_t stride = 0;
  std::uint8_t at(int row, int col) const noexcept {
    return data[static_cast<std::size_t>(row) * stride + static_cast<std::size_t>(col)];
  }
};
// A view of an 8-bit single-channel cv::Mat (empty view for other types).
ImageView view_of(const cv::Mat& m) noexcept;

class Pipeline {
public:
  // Throws seamtrack::Error when the method cannot handle the joint type.
  Pipeline(const config::VisionConfig& vision, const config::SensorConfig& sensor);

  // A result whose buffers are sized for this pipeline (allocates; do it once).
  FrameResult make_result() const;

  void process(const ImageView& frame, FrameResult& out) noexcept;
  void process(const cv::Mat& frame, FrameResult& out) noexcept;
  void reset() noexcept;

  const config::VisionConfig& config() const noexcept { return cfg_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

private:
  struct Corner;
  void run(const ImageView& f, bool use_roi, FrameResult& out) noexcept;
  bool preprocess(const ImageView& f, bool use_roi, FrameResult& out) noexcept;
  bool extract_centre(const ImageView& f, bool use_roi, FrameResult& out) noexcept;
  void steger_refine(const ImageView& f, CentreLine& cl) const noexcept;
  void refill_holes(const ImageView& f, CentreLine& cl) noexcept;
  bool measure_column(const ImageView& f, int col, int lo, int hi, float near, CentreLine& cl) noexcept;
  bool features(const ImageView& f, VisionMethod method, FrameResult& out) noexcept;
  bool main_line(std::size_t n, const double* x, const double* y, Line2& line) noexcept;
  bool second_difference_corners(FrameResult& out) noexcept;
  bool geometric_centre_corners(FrameResult& out) noexcept;
  bool assemble(const ImageView& f, VisionMethod method, FrameResult& out) noexcept;
  bool refine_corners(Corner* corners, int count, Line2* segment_lines) noexcept;
  bool find_break(bool holes_only, int& left_end, int& right_start) const noexcept;
  double two_line_score(double u, Line2* sides = nullptr) const noexcept;
  int scan_groove_root() const noexcept;
  bool find_step(int& left_end, int& right_start) const noexcept;
  double segment_end(const ImageView& f, const Line2& line, int from_col, int dir, double background) const noexcept;
  bool triangulate(FrameResult& out) noexcept;
  void measure(const Line2* plates, FrameResult& out) noexcept;
  void gate(FrameResult& out) noexcept;
  void update_roi(const FrameResult& out) noexcept;
  void remember_frame(const ImageView& f) noexcept;
  std::uint8_t pixel(const ImageView& f, int row, int col) const noexcept;
  const std::uint8_t* prev_row(int row) const noexcept;  // previous frame's row for (20), or null
  void gather_column(const ImageView& f, int col, int lo, int hi) noexcept;

  config::VisionConfig cfg_;
  geometry::SensorModel sensor_;
  int width_, height_;

  // Temporal minimum (20): the previous frame, rows [prev_y0_, prev_y1_].
  std::vector<std::uint8_t> prev_;
  int prev_y0_ = 0, prev_y1_ = -1;
  bool use_min_ = false;

  // Tracked region of interest: per column the rows to search.
  std::vector<int> roi_lo_, roi_hi_;
  int roi_x0_ = 0, roi_x1_ = -1, roi_y0_ = 0, roi_y1_ = -1;
  bool roi_valid_ = false;

  // Preprocessing results for the current pass.
  double background_ = 0;
  int box_x0_ = 0, box_x1_ = -1, box_y0_ = 0, box_y1_ = -1;
  std::vector<double> row_profile_;
  std::vector<std::uint8_t> row_max_, col_max_;
  std::vector<float> band_threshold_;
  std::vector<std::int32_t> histogram_;  // bands x 26 levels (21)

  // Column work buffers.
  std::vector<std::uint8_t> column_, current_;  // one column: temporal minimum, current frame
  std::vector<float> smooth_;
  float taps_[31] = {};
  int radius_ = 0;

  // Point arrays (at most one point per column).
  std::vector<double> px_, py_, mx_, my_, hx_, hy_, fy_, dev_, d2_, tx_, ty_, work_;
  std::vector<int> cols_, turning_;
  std::vector<std::uint8_t> mask_;
  std::vector<std::int32_t> hough_;
  std::size_t n_points_ = 0, n_mid_ = 0;

  // Corner candidates of the current frame.
  struct Candidate {
    int index = 0;  // into mx_/my_
    geometry::Vec2 uv = geometry::Vec2::Zero();
    double d2 = 0, dev = 0;
  };
  std::vector<Candidate> candidates_;
  bool single_bevel(const Candidate& root, FrameResult& out) noexcept;
  std::size_t n_candidates_ = 0;
  Line2 main_{};
  double groove_sign_ = 1;

  // Gross-error gate.
  int track_count_ = 0;  // consecutive agreeing frames
  geometry::Vec2 track_uv_ = geometry::Vec2::Zero();
  int rejections_ = 0;
};

}  // namespace seamtrack::vision
