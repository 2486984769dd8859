// The chessboard target: its spec ("chessboard:9x6:10mm", inner corners), its
// corner coordinates, and a renderer that images it through geometry::Camera
// (distortion included) for simulated camera and hand-eye sessions.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "seamtrack/geometry/camera.hpp"

namespace seamtrack::calib {

struct BoardSpec {
  int cols = 9, rows = 6;  // inner corners
  double square_mm = 10;
  std::string text() const;
  // Inner corners in the board frame (z = 0), row by row, as findChessboardCorners orders them.
  std::vector<geometry::Vec3> corners() const;
};

// "chessboard:COLSxROWS:SIZEmm". Throws seamtrack::Error naming what is wrong.
BoardSpec parse_board(const std::string& text);

// The board seen from c_T_b (board frame -> camera frame): white squares 220, black 30,
// a white border one square wide, anti-aliased edges, background `background`.
cv::Mat render_board(const geometry::Camera& camera, int width, int height, const BoardSpec& board,
                     const geometry::Pose& c_T_b, int background = 90);

}  // namespace seamtrack::calib
