// Exports read back by an independent reader (Assimp): names, counts and coordinates.
#include "lightpaint/io/scene_export.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <fstream>
#include <map>

#include "lightpaint/core/error.hpp"
#include "test_files.hpp"

namespace lightpaint {
namespace {

ExportScene two_parts() {
  ExportScene s;
  s.parts.push_back(
      {"box_face", {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 3}}, {{0, 1, 2}, {0, 2, 3}}, {}});
  ExportPart line{"path", {{0, 0, 1}, {0.5, 0.25, 1.5}, {1, 1, 2}}, {}, {}};
  line.lines = polyline_segments(3, false);
  s.parts.push_back(line);
  return s;
}

// Every mesh of the imported scene by name, its vertices in the world (node transforms applied).
std::map<std::string, std::vector<Vec3d>> read_back(const std::filesystem::path& p, unsigned& lines,
                                                    unsigned& triangles) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(p.string(), aiProcess_PreTransformVertices);
  EXPECT_NE(scene, nullptr) << p << ": " << importer.GetErrorString();
  std::map<std::string, std::vector<Vec3d>> out;
  lines = triangles = 0;
  if (!scene) return out;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* m = scene->mMeshes[i];
    auto& pts = out[m->mName.C_Str()];
    for (unsigned v = 0; v < m->mNumVertices; ++v)
      pts.emplace_back(m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z);
    for (unsigned f = 0; f < m->mNumFaces; ++f)
      (m->mFaces[f].mNumIndices == 2 ? lines : triangles) += 1;
  }
  return out;
}

TEST(SceneExport, glb_obj_and_ply_read_back_with_their_parts) {
  const auto dir = test::temp_dir("export");
  const ExportScene s = two_parts();
  unsigned lines = 0, triangles = 0;
  // glTF: one mesh per part by name; z up turned to glTF's y up by the root node.
  write_scene(dir / "s.glb", s);
  auto glb = read_back(dir / "s.glb", lines, triangles);
  EXPECT_EQ(triangles, 2u);
  EXPECT_EQ(lines, 2u);
  ASSERT_EQ(glb.count("path"), 1u);
  ASSERT_EQ(glb["path"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec3d& p = s.parts[1].points[i];
    EXPECT_LT((glb["path"][i] - Vec3d(p.x(), p.z(), -p.y())).norm(), 1e-6) << i;
  }
  EXPECT_EQ(glb["box_face"].size(), 4u);
  // OBJ: an object per part, lines as `l`.
  write_scene(dir / "s.obj", s);
  auto obj = read_back(dir / "s.obj", lines, triangles);
  EXPECT_EQ(triangles, 2u);
  EXPECT_EQ(lines, 2u);
  std::size_t points = 0;
  for (const auto& [name, pts] : obj) points += pts.size();
  EXPECT_GE(points, 7u);
  // PLY: the faces for any reader, the edges as an edge element; every byte accounted for.
  write_scene(dir / "s.ply", s);
  auto ply = read_back(dir / "s.ply", lines, triangles);
  EXPECT_EQ(triangles, 2u);
  std::size_t ply_points = 0;
  for (const auto& [name, pts] : ply) ply_points += pts.size();
  EXPECT_GE(ply_points, 4u);
  std::ifstream in(dir / "s.ply", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(bytes.find("element edge 2\n"), std::string::npos);
  const std::size_t body = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - body, 7 * 15 + 2 * 13 + 2 * 8u);  // vertices, faces, edges
}

TEST(SceneExport, bad_requests_are_refused_and_write_nothing) {
  const auto dir = test::temp_dir("export-bad");
  EXPECT_THROW(write_scene(dir / "s.stl", two_parts()), InputError);
  EXPECT_THROW(write_scene(dir / "no" / "s.glb", two_parts()), InputError);
  EXPECT_THROW(write_scene(dir / "e.glb", ExportScene{}), InputError);
  ExportScene bad = two_parts();
  bad.parts[1].lines.push_back({0, 7});
  EXPECT_THROW(write_scene(dir / "b.ply", bad), InputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace lightpaint
