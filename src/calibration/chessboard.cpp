#include "lightpaint/calibration/chessboard.hpp"

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

std::vector<Vec3d> Board::corners() const {
  std::vector<Vec3d> p;
  p.reserve(static_cast<std::size_t>(corner_count()));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) p.emplace_back(c * square_m, r * square_m, 0.0);
  return p;
}

Pose Board::T_display_board() const {
  Pose T = Pose::Identity();
  if (origin_display_m) T.translation() = Vec3d(origin_display_m->x(), origin_display_m->y(), 0);
  return T;
}

Pattern make_pattern(const DisplaySpec& display, int cols, int rows) {
  if (cols < 2 || rows < 2)
    throw InputError("a chessboard needs at least 2 x 2 inner corners; got " +
                     std::to_string(cols) + " x " + std::to_string(rows));
  if ((cols + rows) % 2 == 0)
    throw InputError("a chessboard of " + std::to_string(cols) + " x " + std::to_string(rows) +
                     " inner corners looks the same turned by 180 degrees, so its pose is "
                     "ambiguous; make one of --cols and --rows odd and the other even (9 x 6)");
  // cols + 1 squares across, plus one square of white margin on each side.
  const int square = std::min(display.width_px / (cols + 3), display.height_px / (rows + 3));
  if (square < 16)
    throw InputError("the display (" + std::to_string(display.width_px) + " x " +
                     std::to_string(display.height_px) + " px) leaves " + std::to_string(square) +
                     " px per square for " + std::to_string(cols) + " x " + std::to_string(rows) +
                     " inner corners; at least 16 are needed: use fewer corners");
  Pattern pat;
  pat.square_px = square;
  const int board_w = (cols + 1) * square, board_h = (rows + 1) * square;
  const int x0 = (display.width_px - board_w) / 2, y0 = (display.height_px - board_h) / 2;
  pat.first_corner_px = {x0 + square, y0 + square};
  pat.image.width = display.width_px;
  pat.image.height = display.height_px;
  pat.image.rgba.assign(static_cast<std::size_t>(display.width_px) * display.height_px * 4, 255);
  for (int y = y0; y < y0 + board_h; ++y)
    for (int x = x0; x < x0 + board_w; ++x) {
      const int sx = (x - x0) / square, sy = (y - y0) / square;
      if ((sx + sy) % 2 != 0) continue;  // square (0, 0), beyond the first corner, is black
      auto* px = &pat.image.rgba[(static_cast<std::size_t>(y) * display.width_px + x) * 4];
      px[0] = px[1] = px[2] = 0;
    }
  const double pitch_x = display.width_m / display.width_px;
  const double pitch_y = display.height_m / display.height_px;
  pat.board.cols = cols;
  pat.board.rows = rows;
  pat.board.square_m = square * pitch_x;
  pat.square_y_m = square * pitch_y;
  // Pixel-edge coordinates: the display's centre is at (width/2, height/2).
  pat.board.origin_display_m = Vec2d((pat.first_corner_px.x() - display.width_px / 2.0) * pitch_x,
                                     (pat.first_corner_px.y() - display.height_px / 2.0) * pitch_y);
  return pat;
}

namespace {
cv::Mat to_gray(const Image& image) {
  const cv::Mat rgba(image.height, image.width, CV_8UC4,
                     const_cast<std::uint8_t*>(image.rgba.data()));
  cv::Mat gray;
  cv::cvtColor(rgba, gray, cv::COLOR_RGBA2GRAY);
  return gray;
}

double mean_around(const cv::Mat& gray, const cv::Point2d& p, int radius) {
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  double sum = 0;
  int n = 0;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u < 0 || v < 0 || u >= gray.cols || v >= gray.rows) continue;
      sum += gray.at<std::uint8_t>(v, u);
      ++n;
    }
  return n > 0 ? sum / n : -1;
}
}  // namespace

Detection detect_chessboard(const Image& image, int cols, int rows) {
  Detection d;
  if (image.empty()) {
    d.failure = "empty image";
    return d;
  }
  const cv::Mat gray = to_gray(image);
  std::vector<cv::Point2f> corners;
  const cv::Size size(cols, rows);
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(gray, size, corners, flags)) {
    d.failure = "no " + std::to_string(cols) + " x " + std::to_string(rows) +
                " chessboard found (whole board in view, in focus, not over-exposed?)";
    return d;
  }
  // The refinement window: under half the smallest distance between neighbouring corners.
  double spacing = 1e9;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c + 1 < cols; ++c) {
      const auto& a = corners[static_cast<std::size_t>(r * cols + c)];
      const auto& b = corners[static_cast<std::size_t>(r * cols + c + 1)];
      spacing = std::min(spacing, static_cast<double>(cv::norm(a - b)));
    }
  const int win = std::clamp(static_cast<int>(spacing * 0.4), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  // The square diagonally beyond the first corner is black (Board); beyond the last corner it is
  // black too only if cols + rows is even, so compare the two ends' outer squares.
  const auto at = [&](int r, int c) {
    const auto& p = corners[static_cast<std::size_t>(r * cols + c)];
    return cv::Point2d(p.x, p.y);
  };
  const cv::Point2d first = at(0, 0), first_out = first + (first - at(1, 1)) * 0.5;
  const cv::Point2d last = at(rows - 1, cols - 1),
                    last_out = last + (last - at(rows - 2, cols - 2)) * 0.5;
  const int radius = std::max(1, static_cast<int>(spacing * 0.1));
  const double v_first = mean_around(gray, first_out, radius);
  const double v_last = mean_around(gray, last_out, radius);
  const bool same_colour_ends = (cols + rows) % 2 == 0;
  if (!same_colour_ends && v_first >= 0 && v_last >= 0 && v_first > v_last)
    std::reverse(corners.begin(), corners.end());
  d.corners.reserve(corners.size());
  for (const auto& p : corners) d.corners.emplace_back(p.x, p.y);
  return d;
}

}  // namespace lightpaint
