#include "lightpaint/io/atomic_file.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace lightpaint
