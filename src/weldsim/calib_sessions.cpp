#include "seamtrack/weldsim/calib_sessions.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "seamtrack/calib/laser_calib.hpp"
#include "seamtrack/common/error.hpp"
#include "seamtrack/geometry/pose.hpp"
#include "seamtrack/sim/random.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/weldsim/board_image.hpp"

namespace seamtrack::weldsim {

using calib::Session;
using calib::SessionView;
using calib::ViewRole;
using geometry::Mat3;
using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Shot {
  cv::Mat image;
  sim::GroundTruth gt;
  sim::RenderStatus status = sim::RenderStatus::ok;
};

Shot shoot(sim::Renderer& r, const Pose& w_T_e, std::uint64_t frame) {
  Shot s;
  s.image = cv::Mat(r.height(), r.width(), CV_8UC1);
  s.gt = r.make_ground_truth();
  s.status = r.render(w_T_e, frame, {s.image.data, s.image.cols, s.image.rows, std::ptrdiff_t(s.image.step)}, s.gt);
  return s;
}

int stripe_columns(const sim::GroundTruth& gt) {
  int n = 0;
  for (float v : gt.centre_v) n += !std::isnan(v);
  return n;
}

Mat3 small_rotation(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Vec3::UnitZ()) * Eigen::AngleAxisd(ry, Vec3::UnitY()) *
          Eigen::AngleAxisd(rx, Vec3::UnitX()))
      .toRotationMatrix();
}

double angle_between(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

sim::Scene plate_scene(const geometry::SensorSettings& truth, std::uint64_t seed, double read_noise) {
  sim::Scene sc;
  sc.name = "calibration plate";
  sc.seed = seed;
  sc.sensor = truth;
  sc.joint.type = sim::JointType::flat;
  sc.joint.half_width = 150;
  sc.optics.read_noise = read_noise;
  return sc;
}

// A view named PREFIX-NN (NN from 00), seen from w_T_e.
SessionView named_view(const char* prefix, std::size_t k, ViewRole role, const Pose& w_T_e) {
  SessionView v;
  char name[32];
  std::snprintf(name, sizeof name, "%s-%02zu", prefix, k);
  v.name = name;
  v.role = role;
  v.w_T_e = w_T_e;
  return v;
}

// The view's pixels, written as NAME.png next to the session.
void keep_image(SessionView& v, const cv::Mat& pixels) {
  v.pixels = pixels;
  v.image = v.name + ".png";
}

Vec2 noisy(const Vec2& p, sim::SplitMix& rng, double sigma) {
  if (sigma <= 0) return p;
  const auto [a, b] = rng.gaussian_pair();
  return p + sigma * Vec2(a, b);
}

}  // namespace

Session simulate_laser_session(const LaserSessionOptions& o) {
  if (o.stripe_views < 3) throw Error("simulate: the rotation method needs at least 3 stripe views");
  Session s;
  s.truth = o.truth;
  s.plate_normal = Vec3::UnitZ();
  s.plate_offset = 0;
  sim::SplitMix rng(o.seed * 7919 + 17);
  const Pose e_T_c = o.truth.hand_eye, c_T_e = e_T_c.inverse();

  // Stripe views: one lens centre, orientations tilted about it (§3.1).
  sim::Renderer plate(plate_scene(o.truth, o.seed, o.read_noise));
  const Pose w_T_c0 = plate.pose_on_seam(150) * e_T_c;
  std::vector<Mat3> accepted;
  for (int attempt = 0; attempt < 600 && int(accepted.size()) < o.stripe_views; ++attempt) {
    const double t = o.max_tilt_deg * kDeg;
    Mat3 r = w_T_c0.linear();
    if (attempt > 0) {
      // One draw per statement (argument order is unspecified): z, y, x as GCC evaluates them.
      const double rz = (2 * rng.uniform() - 1) * 25 * kDeg, ry = (2 * rng.uniform() - 1) * t,
                   rx = (2 * rng.uniform() - 1) * t;
      r = w_T_c0.linear() * small_rotation(rx, ry, rz);
    }
    bool distinct = true;
    for (const auto& a : accepted) distinct = distinct && angle_between(a, r) > 2 * kDeg;
    if (!distinct) continue;
    const Pose w_T_e = geometry::make_pose(r, w_T_c0.translation()) * c_T_e;
    Shot shot = shoot(plate, w_T_e, accepted.size());
    if (shot.status != sim::RenderStatus::ok || stripe_columns(shot.gt) < 0.6 * plate.width()) continue;
    SessionView v = named_view("stripe", accepted.size(), ViewRole::stripe, w_T_e);
    if (o.images) {
      keep_image(v, shot.image);
    } else {
      for (int u = 0; u < plate.width(); u += std::max(1, o.column_step)) {
        const float cv = shot.gt.centre_v[std::size_t(u)];
        if (std::isnan(cv)) continue;
        v.points.push_back(Vec2(u, cv + (o.stripe_noise_px > 0 ? o.stripe_noise_px * rng.gaussian_pair().first : 0.0)));
      }
    }
    s.views.push_back(std::move(v));
    accepted.push_back(r);
  }
  if (int(accepted.size()) < o.stripe_views)
    throw Error("simulate: found only " + std::to_string(accepted.size()) + " usable rotations; lower max_tilt_deg");

  // Block views: the step block, one orientation (so one d), shifted along the seam and in height.
  if (o.block_views > 0) {
    sim::Scene sc = plate_scene(o.truth, o.seed + 1, o.read_noise);
    sc.name = "calibration block";
    sc.joint.type = sim::JointType::step;
    sc.joint.width = o.block_width;
    sc.joint.height = o.block_height;
    sim::Renderer block(sc);
    s.block_height = o.block_height;
    const double dz[] = {0, 1.5, -1.5, 3, -3, 0.75, -0.75, 2.25};
    for (int k = 0, attempt = 0; k < o.block_views && attempt < 4 * o.block_views + 8; ++attempt) {
      Pose w_T_e = block.pose_on_seam(100 + 7.0 * attempt);
      w_T_e.pretranslate(Vec3(0, 0, o.block_height + dz[attempt % 8]));
      Shot shot = shoot(block, w_T_e, 1000 + std::uint64_t(attempt));
      const auto& l = shot.gt.features[std::size_t(sim::Feature::left_edge)];
      const auto& r = shot.gt.features[std::size_t(sim::Feature::right_edge)];
      // A corner sits exactly on the occlusion boundary, so on_stripe is unreliable there:
      // require the rendered stripe to reach it instead.
      auto reached = [&](const sim::FeaturePoint& f) {
        if (!f.defined || !f.in_image) return false;
        const int u = int(std::lround(f.pixel.x()));
        for (int du = -2; du <= 2; ++du) {
          const int c = u + du;
          if (c < 0 || c >= block.width()) continue;
          const float v = shot.gt.centre_v[std::size_t(c)];
          if (!std::isnan(v) && std::abs(v - f.pixel.y()) < 3) return true;
        }
        return false;
      };
      if (shot.status != sim::RenderStatus::ok || !reached(l) || !reached(r)) continue;
      const double d = (l.world - r.world).norm();
      if (s.block_distance == 0) s.block_distance = d;
      if (std::abs(d - s.block_distance) > 1e-6) throw Error("simulate: block views disagree on d");
      SessionView v = named_view("block", std::size_t(k), ViewRole::block, w_T_e);
      if (o.images) {
        keep_image(v, shot.image);
      } else {
        v.break_points =
            std::array<Vec2, 2>{noisy(l.pixel, rng, o.stripe_noise_px), noisy(r.pixel, rng, o.stripe_noise_px)};
        for (int u = 0; u < block.width(); u += std::max(1, o.column_step)) {
          const float cv = shot.gt.centre_v[std::size_t(u)];
          if (!std::isnan(cv)) v.points.push_back(Vec2(u, cv + o.stripe_noise_px * rng.gaussian_pair().first));
        }
      }
      v.truth = {{"left_edge", l.world}, {"right_edge", r.world}};
      s.views.push_back(std::move(v));
      ++k;
    }
  }
  return s;
}

Session simulate_board_session(const BoardSessionOptions& o) {
  Session s;
  s.truth = o.truth;
  s.board = o.board.text();
  sim::SplitMix rng(o.seed * 104729 + 3);
  const geometry::Camera cam(o.truth.intrinsics, o.truth.distortion);
  const auto corners = o.board.corners();
  const Vec3 centre((o.board.cols - 1) * o.board.square_mm / 2, (o.board.rows - 1) * o.board.square_mm / 2, 0);
  // Distance at which the board spans about 60 % of the image width.
  const double board_w = (o.board.cols + 1) * o.board.square_mm;
  const double z = board_w * o.truth.intrinsics.kx / (0.6 * o.truth.width);
  // Hand-eye: the board lies fixed on the table, its z axis down, so the camera
  // (on the board's -z side) looks down at it from above.
  const Pose w_T_b = geometry::make_pose(Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix(), Vec3(800, 0, 0));
  for (int attempt = 0; attempt < 2000 && int(s.views.size()) < o.views; ++attempt) {
    const double t = o.max_tilt_deg * kDeg;
    // Tilt about the board centre, then place it anywhere the corners stay inside.
    // One draw per statement (argument order is unspecified): last argument first, as GCC.
    const double rz = (2 * rng.uniform() - 1) * 0.5, ry = (2 * rng.uniform() - 1) * t, rx = (2 * rng.uniform() - 1) * t;
    const Mat3 r = small_rotation(rx, ry, rz);
    const double zz = z * (0.85 + 0.3 * rng.uniform());
    const double oy = (2 * rng.uniform() - 1) * 0.25 * zz * o.truth.height / o.truth.intrinsics.ky;
    const Vec3 off((2 * rng.uniform() - 1) * 0.25 * zz * o.truth.width / o.truth.intrinsics.kx, oy, zz);
    const Pose c_T_b = geometry::make_pose(r, off - r * centre);
    bool inside = true;
    for (const auto& p : corners) {
      const auto px = cam.project(c_T_b * p);
      inside =
          inside && px && px->x() > 15 && px->y() > 15 && px->x() < o.truth.width - 16 && px->y() < o.truth.height - 16;
    }
    if (!inside) continue;
    SessionView v = named_view("board", s.views.size(), ViewRole::board, Pose::Identity());
    v.pixels = render_board(cam, o.truth.width, o.truth.height, o.board, c_T_b);
    if (o.noise > 0) {
      cv::Mat n(v.pixels.size(), CV_32F);
      for (int y = 0; y < n.rows; ++y)
        for (int x = 0; x < n.cols; x += 2) {
          const auto [a, b] = rng.gaussian_pair();
          n.at<float>(y, x) = float(a * o.noise);
          if (x + 1 < n.cols) n.at<float>(y, x + 1) = float(b * o.noise);
        }
      cv::Mat f;
      v.pixels.convertTo(f, CV_32F);
      f += n;
      f.convertTo(v.pixels, CV_8U);
    }
    v.image = v.name + ".png";
    v.w_T_e = o.robot ? Pose(w_T_b * c_T_b.inverse() * o.truth.hand_eye.inverse()) : Pose::Identity();
    s.views.push_back(std::move(v));
  }
  if (int(s.views.size()) < o.views) throw Error("simulate: could not place the board in enough views");
  return s;
}

Session simulate_seam_session(const SeamSessionOptions& o) {
  sim::Scene sc;
  sc.name = "verification V-groove";
  sc.seed = o.seed;
  sc.sensor = o.truth;
  sc.joint.type = sim::JointType::v_groove;
  sc.joint.included_angle = 90 * kDeg;
  sc.joint.depth = 10;
  // Roughly where the chapter's Table 1 seam runs: from (1019, 38) towards (947, 237), top at z = 47.
  sc.path.start = Vec3(1030, 10, 47);
  sc.path.heading = 110 * kDeg;
  sc.path.segments = {{120.0, 0.0}, {200.0, 1.0 / 600.0}, {100.0, 0.0}};
  sc.optics.read_noise = o.read_noise;
  sim::Renderer r(sc);
  Session s;
  s.truth = o.truth;
  for (int k = 0; k < o.views; ++k) {
    const Pose w_T_e = r.pose_on_seam(20 + o.step_mm * k);
    Shot shot = shoot(r, w_T_e, std::uint64_t(k));
    if (shot.status != sim::RenderStatus::ok) continue;
    SessionView v = named_view("seam", std::size_t(k + 1), ViewRole::seam, w_T_e);
    keep_image(v, shot.image);
    for (auto f : {sim::Feature::left_edge, sim::Feature::root, sim::Feature::right_edge}) {
      const auto& p = shot.gt.features[std::size_t(f)];
      if (p.defined && p.on_stripe) v.truth.push_back({std::string(sim::to_string(f)), p.world});
    }
    s.views.push_back(std::move(v));
  }
  return s;
}

std::string write_session(Session& s, const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (auto& v : s.views)
    if (!v.pixels.empty()) {
      const auto path = (std::filesystem::path(dir) / v.image).string();
      if (!cv::imwrite(path, v.pixels)) throw Error("cannot write " + path);
    }
  s.dir = dir;
  auto path = (std::filesystem::path(dir) / "session.yaml").string();
  calib::save_session(s, path);
  s.source = path;
  return path;
}

namespace {
void accumulate(SweepStats& s, const calib::PlaneError& e, int n) {
  s.normal_deg_mean += e.normal_deg / n;
  s.normal_deg_max = std::max(s.normal_deg_max, e.normal_deg);
  s.distance_pct_mean += 100 * std::abs(e.distance_rel) / n;
  s.distance_pct_max = std::max(s.distance_pct_max, 100 * std::abs(e.distance_rel));
}
}  // namespace

std::vector<SweepRow> sweep_laser_methods(const std::vector<double>& noise_px, const std::vector<double>& d_error_mm,
                                          int repeats, const LaserSessionOptions& base) {
  std::vector<SweepRow> rows;
  for (double noise : noise_px)
    for (double de : d_error_mm) {
      SweepRow row{noise, de, {}, {}, {}};
      for (int k = 1; k <= repeats; ++k) {
        LaserSessionOptions o = base;
        o.stripe_noise_px = noise;
        o.seed = std::uint64_t(k);
        const Session s = simulate_laser_session(o);
        calib::LaserCalibOptions lo;
        lo.distance = s.block_distance + de;
        accumulate(row.rotation, *calib::calibrate_laser_plane(s, *s.truth, lo).error_vs_truth, repeats);
        lo.scale = calib::ScaleFrom::block_height;
        lo.height = s.block_height + de;
        accumulate(row.rotation_height, *calib::calibrate_laser_plane(s, *s.truth, lo).error_vs_truth, repeats);
        lo.method = calib::PlaneMethod::planes;
        accumulate(row.planes, *calib::calibrate_laser_plane(s, *s.truth, lo).error_vs_truth, repeats);
      }
      rows.push_back(row);
    }
  return rows;
}

}  // namespace seamtrack::weldsim
