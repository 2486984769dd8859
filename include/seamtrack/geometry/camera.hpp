// Pinhole camera with the chapter's intrinsics (eq. 1) and optional OpenCV
// distortion (k1 k2 p1 p2 k3). Pixels follow OpenCV: the centre of the top-left
// pixel is (0, 0).
#pragma once

#include <optional>

#include "seamtrack/geometry/types.hpp"

namespace seamtrack::geometry {

struct Intrinsics {
  double kx = 0;  // focal length in pixels along u
  double ky = 0;  // focal length in pixels along v
  double u0 = 0;  // principal point
  double v0 = 0;

  Mat3 matrix() const noexcept;  // M_in of (1)
};

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool is_zero() const noexcept { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

class Camera {
public:
  Camera() = default;
  explicit Camera(const Intrinsics& intrinsics, const Distortion& distortion = {});

  const Intrinsics& intrinsics() const noexcept { return k_; }
  const Distortion& distortion() const noexcept { return d_; }

  // Normalised image coordinates [x_c1, y_c1] of a pixel with distortion removed (5).
  // Distorted-to-ideal is solved by Newton iteration; nullopt if it does not converge
  // (a pixel far outside the lens model's valid region).
  std::optional<Vec2> normalize(const Vec2& pixel) const noexcept;

  // Pixel of a normalised point, distortion applied.
  Vec2 to_pixel(const Vec2& normalized) const noexcept;

  // Projects a camera-frame point by (1); nullopt when z <= 0.
  std::optional<Vec2> project(const Vec3& p_camera) const noexcept;

  // The OpenCV distortion model on normalised coordinates, with its Jacobian.
  Vec2 distort(const Vec2& xy, Mat2* jacobian = nullptr) const noexcept;

  // A distorted pixel mapped to where an ideal pinhole camera would see it.
  std::optional<Vec2> undistort_pixel(const Vec2& pixel) const noexcept;

private:
  Intrinsics k_{};
  Distortion d_{};
};

}  // namespace seamtrack::geometry
