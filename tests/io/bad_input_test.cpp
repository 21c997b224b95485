// Each kind of bad model file: a clear InputError (what, where, what to do), never a crash or hang.
#include <gtest/gtest.h>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/model.hpp"
#include "test_files.hpp"

namespace lightpaint {
namespace {

// Loads `path` and returns the InputError's message; fails the test if it loads.
std::string error_of(const std::filesystem::path& path, const LoadOptions& options = {}) {
  try {
    load_model(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " loaded but should not";
  return {};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(BadModel, missing_file) {
  const std::string e = error_of("/nonexistent/model.obj");
  EXPECT_TRUE(has(e, "no such file")) << e;
  EXPECT_TRUE(has(e, "/nonexistent/model.obj")) << e;
}

TEST(BadModel, folder_instead_of_file) {
  const std::string e = error_of(test::temp_dir("dir"));
  EXPECT_TRUE(has(e, "folder")) << e;
}

TEST(BadModel, unknown_format) {
  const auto f = test::write_file(test::temp_dir("unknown") / "model.foo", "hello");
  const std::string e = error_of(f);
  EXPECT_TRUE(has(e, "unknown model format '.foo'")) << e;
  EXPECT_TRUE(has(e, "OBJ")) << e;  // says what it reads
}

TEST(BadModel, empty_file) {
  const auto f = test::write_file(test::temp_dir("empty") / "model.obj", "");
  EXPECT_TRUE(has(error_of(f), "empty")) << error_of(f);
}

TEST(BadModel, truncated_binary_stl) {
  // 80-byte header, then a count of 1000 triangles but the data of only one.
  std::string stl(80, ' ');
  const std::uint32_t count = 1000;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  stl.append(50, '\0');
  const auto f = test::write_file(test::temp_dir("stl") / "cut.stl", stl);
  const std::string e = error_of(f);
  EXPECT_TRUE(has(e, "truncated")) << e;
}

TEST(BadModel, truncated_off) {
  const auto f =
      test::write_file(test::temp_dir("off") / "cut.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n");
  const std::string e = error_of(f);
  EXPECT_FALSE(e.empty());
}

TEST(BadModel, corrupt_text) {
  const auto f = test::write_file(test::temp_dir("garbage") / "g.ply",
                                  "ply\nformat ascii 1.0\nelement vertex banana\nend_header\n???");
  EXPECT_FALSE(error_of(f).empty());
}

TEST(BadModel, zero_triangles) {
  const auto f = test::write_file(test::temp_dir("points") / "points.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n");
  const std::string e = error_of(f);
  EXPECT_TRUE(has(e, "no triangles") || has(e, "cannot be read")) << e;
}

TEST(BadModel, nan_coordinates) {
  const auto f =
      test::write_file(test::temp_dir("nan") / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string e = error_of(f);
  EXPECT_TRUE(has(e, "non-finite") || has(e, "cannot be read")) << e;
}

TEST(BadModel, infinite_coordinates_in_ply) {
  const auto f = test::write_file(test::temp_dir("inf") / "inf.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                  "property float y\nproperty float z\nelement face 1\n"
                                  "property list uchar int vertex_indices\nend_header\n"
                                  "0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n");
  const std::string e = error_of(f);
  EXPECT_TRUE(has(e, "vertex 1 has a non-finite coordinate")) << e;
}

TEST(BadModel, ply_header_without_end_hangs_nothing) {
  // Found by the fuzzer: Assimp 5.2 spins forever on this header; our reader refuses it.
  const auto f = test::write_file(test::temp_dir("plyhang") / "hang.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                  "property list uchar int vertex_indy float y\nproper0 0 0\n");
  EXPECT_TRUE(has(error_of(f), "end_header")) << error_of(f);
}

TEST(BadModel, ply_face_index_out_of_range) {
  const auto f = test::write_file(test::temp_dir("plyidx") / "idx.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                  "property float y\nproperty float z\nelement face 1\n"
                                  "property list uchar int vertex_indices\nend_header\n"
                                  "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_TRUE(has(error_of(f), "refers to vertex 3")) << error_of(f);
}

TEST(BadModel, ascii_stl_cut_short) {
  const auto f = test::write_file(test::temp_dir("stlascii") / "cut.stl",
                                  "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
  EXPECT_TRUE(has(error_of(f), "ends early")) << error_of(f);
}

TEST(BadModel, index_out_of_range) {
  const auto f = test::write_file(test::temp_dir("index") / "idx.off",
                                  "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const std::string e = error_of(f);
  EXPECT_TRUE(has(e, "refers to vertex 7 but there are only 3")) << e;
}

TEST(BadModel, absurd_declared_sizes) {
  const auto f = test::write_file(test::temp_dir("absurd") / "huge.off",
                                  "OFF\n2000000000 2000000000 0\n0 0 0\n");
  EXPECT_TRUE(has(error_of(f), "more than the file can hold")) << error_of(f);
  const auto g =
      test::write_file(test::temp_dir("absurdply") / "huge.ply",
                       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                       "property float x\nproperty float y\nproperty float z\n"
                       "end_header\n0000");
  EXPECT_TRUE(has(error_of(g), "more than the file can hold")) << error_of(g);
}

TEST(BadModel, file_over_the_size_limit) {
  const auto f =
      test::write_file(test::temp_dir("limit") / "big.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  LoadOptions small;
  small.max_file_bytes = 10;
  EXPECT_TRUE(has(error_of(f, small), "limit")) << error_of(f, small);
}

TEST(BadModel, more_triangles_than_the_limit) {
  const auto f = test::write_file(test::temp_dir("tris") / "two.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  LoadOptions small;
  small.max_triangles = 1;
  EXPECT_TRUE(has(error_of(f, small), "decimate")) << error_of(f, small);
}

}  // namespace
}  // namespace lightpaint
