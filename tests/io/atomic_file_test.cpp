#include "lightpaint/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/image_io.hpp"
#include "test_files.hpp"

namespace lightpaint {
namespace {

std::size_t files_in(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST(AtomicFile, writes_the_whole_text) {
  const auto dir = test::temp_dir("atomic");
  write_text_file(dir / "a.json", "{\"x\": 1}\n");
  std::ifstream in(dir / "a.json");
  std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(s, "{\"x\": 1}\n");
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(AtomicFile, failed_write_leaves_the_old_file_and_no_temporary) {
  const auto dir = test::temp_dir("atomic-fail");
  write_text_file(dir / "a.txt", "old");
  EXPECT_THROW(write_atomically(dir / "a.txt",
                                [](const std::filesystem::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw Error("disk full");
                                }),
               Error);
  std::ifstream in(dir / "a.txt");
  std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(s, "old");
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(AtomicFile, missing_folder_is_bad_input) {
  EXPECT_THROW(write_text_file("/nonexistent-folder/x.txt", "x"), InputError);
}

TEST(ImageIo, png_round_trip_and_unknown_extension_refused) {
  const auto dir = test::temp_dir("png");
  Image img;
  img.width = 3;
  img.height = 2;
  for (int i = 0; i < 6; ++i) img.rgba.insert(img.rgba.end(), {std::uint8_t(40 * i), 7, 9, 255});
  write_image(dir / "x.png", img);
  const Image back = read_image(dir / "x.png");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_THROW(write_image(dir / "x.nothing", img), InputError);
  EXPECT_EQ(files_in(dir), 1u);
  EXPECT_THROW(read_image(dir / "missing.png"), InputError);
}

Image gradient(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.rgba.insert(img.rgba.end(),
                      {std::uint8_t(x * 255 / (w - 1)), std::uint8_t(y * 255 / (h - 1)),
                       std::uint8_t((x + y) % 2 ? 200 : 30), 255});
  return img;
}

// The formats models carry their textures in (TGA, BMP: exported models; JPEG: photo textures)
// read back what was written: exactly where the format is lossless, within JPEG's error else.
TEST(ImageIo, tga_bmp_and_jpeg_read_back_what_was_written) {
  const auto dir = test::temp_dir("formats");
  const Image img = gradient(40, 24);
  for (const char* name : {"x.tga", "x.bmp", "X.PNG"}) {
    write_image(dir / name, img);
    EXPECT_EQ(read_image(dir / name).rgba, img.rgba) << name;
  }
  write_image(dir / "x.jpg", img);
  const Image jpg = read_image(dir / "x.jpg");
  ASSERT_EQ(jpg.rgba.size(), img.rgba.size());
  double err = 0;
  for (std::size_t i = 0; i < img.rgba.size(); ++i) err += std::abs(jpg.rgba[i] - img.rgba[i]);
  EXPECT_LT(err / static_cast<double>(img.rgba.size()), 6.0);  // quality 95, a checker in blue
}

// A 16-bit linear PNG keeps 16 bits: read back 8-bit, each value is the top byte of what was
// written; the file says so (bit depth 16 in its IHDR).
TEST(ImageIo, sixteen_bit_png_keeps_its_bits) {
  const auto dir = test::temp_dir("png16");
  const int w = 5, h = 3;
  std::vector<std::uint16_t> rgb;
  for (int i = 0; i < w * h * 3; ++i) rgb.push_back(static_cast<std::uint16_t>(i * 4000 + 123));
  write_png16(dir / "lin.png", w, h, rgb.data());
  std::ifstream in(dir / "lin.png", std::ios::binary);
  std::string head(26, '\0');
  in.read(head.data(), 26);
  EXPECT_EQ(static_cast<int>(head[24]), 16);  // IHDR bit depth
  EXPECT_EQ(static_cast<int>(head[25]), 2);   // colour type RGB
  const Image back = read_image(dir / "lin.png");
  ASSERT_EQ(back.width, w);
  for (int i = 0; i < w * h; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(back.rgba[4 * i + c], rgb[3 * i + c] >> 8);
  EXPECT_THROW(write_png16(dir / "lin.tif", w, h, rgb.data()), InputError);
}

TEST(ImageIo, a_file_that_is_not_an_image_is_refused_with_the_reason) {
  const auto dir = test::temp_dir("notimage");
  write_text_file(dir / "t.png", "this is text, not a picture");
  try {
    read_image(dir / "t.png");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("TGA"), std::string::npos) << e.what();
  }
  write_text_file(dir / "empty.png", "");
  EXPECT_THROW(read_image(dir / "empty.png"), InputError);
  EXPECT_TRUE(decode_image("GIF89a", 6).empty());
}

}  // namespace
}  // namespace lightpaint
