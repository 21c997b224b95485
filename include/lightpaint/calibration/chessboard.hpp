#pragma once
// The calibration chessboard: its geometry, the pattern a display shows, and finding its corners
// in a photograph (the paper's §3.1.2: "a chessboard pattern is shown on the display").
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/core/display_spec.hpp"
#include "lightpaint/core/image.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// A chessboard of cols x rows inner corners. Its frame (the board frame) has its origin at the
/// first inner corner, x along a row, y across rows, z = x × y into the board. The square beyond
/// the first inner corner (diagonally outside it) is black: that fixes the corner order.
struct Board {
  int cols = 9;
  int rows = 6;
  double square_m = 0.025;
  /// When the board is shown on a display with its axes along the display's (as `calibrate
  /// pattern` draws it): the first inner corner in the display frame (architecture.md), metres.
  std::optional<Vec2d> origin_display_m;

  int corner_count() const { return cols * rows; }
  /// The inner corners in the board frame, row by row (OpenCV's order).
  std::vector<Vec3d> corners() const;
  /// The board frame in the display frame; identity when the placement is not known.
  Pose T_display_board() const;
};

/// A chessboard image for a display at its native resolution, squares a whole number of pixels.
struct Pattern {
  Image image;  ///< display's width x height, RGBA
  Board board;  ///< square_m from the pixel pitch, origin_display_m set
  int square_px = 0;
  Eigen::Vector2i first_corner_px{0, 0};  ///< the first inner corner, in pixel-edge coordinates
  double square_y_m = 0;                  ///< the square's height, from the pitch across rows
};

/// The largest squares that fit cols+1 by rows+1 squares plus a white margin of one square on
/// each side (detectors need the quiet zone), centred. Throws InputError when a square would be
/// under 16 pixels (corner refinement needs room), the board has fewer than 2 inner corners in
/// a direction, or cols + rows is even (such a board looks the same turned by 180°).
Pattern make_pattern(const DisplaySpec& display, int cols, int rows);

/// Why a board was not found, or its corners (cols x rows, OpenCV's order, sub-pixel).
struct Detection {
  std::vector<Vec2d> corners;
  std::string failure;  ///< empty when found
  bool found() const { return failure.empty(); }
};

/// OpenCV's chessboard detector with sub-pixel refinement, then the order fixed so the square
/// beyond the first corner is the dark one (OpenCV may return the board turned by 180°).
Detection detect_chessboard(const Image& image, int cols, int rows);

}  // namespace lightpaint
