// The terminal QR code of the display page's URL reads back as that URL (ZBar's decoder: Debian's
// OpenCV is built without its QR decoder, quirc).
#include "lightpaint/live/qr.hpp"

#include <gtest/gtest.h>

#include <zbar.h>

#include <opencv2/core.hpp>
#include <sstream>

namespace lightpaint {
namespace {

// The half-block text as the picture a terminal shows: light cells white, 4 px per module.
cv::Mat picture(const std::string& qr) {
  std::vector<std::string> rows;
  std::stringstream ss(qr);
  for (std::string line; std::getline(ss, line);) rows.push_back(line);
  const std::string full = "\u2588", upper = "\u2580", lower = "\u2584";
  std::vector<std::vector<int>> cells;  // per row: 0 none, 1 upper, 2 lower, 3 full
  for (const std::string& r : rows) {
    std::vector<int> c;
    for (std::size_t i = 0; i < r.size();) {
      if (r.compare(i, 3, full) == 0)
        c.push_back(3), i += 3;
      else if (r.compare(i, 3, upper) == 0)
        c.push_back(1), i += 3;
      else if (r.compare(i, 3, lower) == 0)
        c.push_back(2), i += 3;
      else
        c.push_back(0), i += 1;
    }
    cells.push_back(c);
  }
  const int k = 4, w = static_cast<int>(cells[0].size()), h = 2 * static_cast<int>(cells.size());
  cv::Mat img(h * k, w * k, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < static_cast<int>(cells.size()); ++y)
    for (int x = 0; x < w; ++x) {
      const int c = cells[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
      if (c & 1) img(cv::Rect(x * k, 2 * y * k, k, k)).setTo(255);
      if (c & 2) img(cv::Rect(x * k, (2 * y + 1) * k, k, k)).setTo(255);
    }
  return img;
}

TEST(TerminalQr, reads_back_as_the_url) {
  const std::string url = "http://192.168.1.20:8765/display?token=0123456789abcdef0123456789abcdef";
  const std::string qr = terminal_qr(url);
  ASSERT_GT(qr.size(), 100u);
  using namespace zbar;  // its C API, declared in a namespace in C++
  const cv::Mat img = picture(qr);
  zbar_image_scanner_t* scanner = zbar_image_scanner_create();
  zbar_image_scanner_set_config(scanner, ZBAR_NONE, ZBAR_CFG_ENABLE, 1);
  zbar_image_t* image = zbar_image_create();
  zbar_image_set_format(image, zbar_fourcc('Y', '8', '0', '0'));
  zbar_image_set_size(image, static_cast<unsigned>(img.cols), static_cast<unsigned>(img.rows));
  zbar_image_set_data(image, img.data, img.total(), nullptr);
  ASSERT_EQ(zbar_scan_image(scanner, image), 1);
  const zbar_symbol_t* symbol = zbar_image_first_symbol(image);
  ASSERT_NE(symbol, nullptr);
  EXPECT_EQ(zbar_symbol_get_type(symbol), ZBAR_QRCODE);
  EXPECT_EQ(std::string(zbar_symbol_get_data(symbol)), url);
  zbar_image_destroy(image);
  zbar_image_scanner_destroy(scanner);
}

}  // namespace
}  // namespace lightpaint
