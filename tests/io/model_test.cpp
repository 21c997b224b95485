#include "lightpaint/io/model.hpp"

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Exporter.hpp>

#include <fstream>
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/io/image_io.hpp"

#include "test_files.hpp"

namespace lightpaint {
namespace {

std::string data(const std::string& name) {
  // Appended, not `std::string(...) + "/" + name`: GCC 12 warns falsely about that (PR 105329)
  // once the unity build inlines it.
  std::string path = LIGHTPAINT_TEST_DATA;
  path += '/';
  path += name;
  return path;
}

TEST(LoadModel, reads_off_sample_models_with_their_published_counts) {
  const LoadedModel tri = load_model(data("triceratops.off"));
  EXPECT_EQ(tri.mesh.positions.size(), 2832u);
  EXPECT_EQ(tri.mesh.triangles.size(), 5660u);
  EXPECT_FALSE(tri.mesh.has_uv());
  const LoadedModel dino = load_model(data("dino.off"));  // COFF: vertex colours
  EXPECT_EQ(dino.mesh.positions.size(), 3916u);
  EXPECT_EQ(dino.mesh.triangles.size(), 7828u);
  EXPECT_TRUE(validate(dino.mesh).closed());
}

// A scene of two instances of one box mesh under translated nodes, with UVs and a material
// whose diffuse texture is "checker.png".
aiScene* two_box_scene() {
  const Mesh box = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  auto* scene = new aiScene;
  scene->mRootNode = new aiNode("root");
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial;
  aiString tex("checker.png");
  scene->mMaterials[0]->AddProperty(&tex, AI_MATKEY_TEXTURE_DIFFUSE(0));
  scene->mNumMaterials = 1;
  scene->mMeshes = new aiMesh*[1];
  scene->mNumMeshes = 1;
  auto* m = new aiMesh;
  scene->mMeshes[0] = m;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mMaterialIndex = 0;
  // One vertex per corner, so each face can carry its own UVs.
  m->mNumVertices = static_cast<unsigned>(3 * box.triangles.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  m->mTextureCoords[0] = new aiVector3D[m->mNumVertices];
  m->mNumUVComponents[0] = 2;
  m->mNumFaces = static_cast<unsigned>(box.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3];
    for (unsigned k = 0; k < 3; ++k) {
      const Vec3d& p = box.positions[box.triangles[f][k]];
      m->mVertices[3 * f + k] = aiVector3D(float(p.x()), float(p.y()), float(p.z()));
      m->mTextureCoords[0][3 * f + k] = aiVector3D(0.25f * k, 0.5f, 0);
      m->mFaces[f].mIndices[k] = 3 * f + k;
    }
  }
  scene->mRootNode->mNumChildren = 2;
  scene->mRootNode->mChildren = new aiNode*[2];
  for (unsigned c = 0; c < 2; ++c) {
    auto* node = new aiNode("box" + std::to_string(c));
    node->mParent = scene->mRootNode;
    node->mTransformation =
        aiMatrix4x4::Translation(aiVector3D(10.f * c, 0, 0), node->mTransformation);
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{0};
    scene->mRootNode->mChildren[c] = node;
  }
  return scene;
}

class ExportedFormats : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(ExportedFormats, merges_instances_with_node_transforms_applied) {
  const auto [format_id, ext] = GetParam();
  const auto dir = test::temp_dir(std::string("fmt-") + format_id);
  Image checker;
  checker.width = checker.height = 4;
  checker.rgba.assign(64, 200);
  write_image(dir / "checker.png", checker);
  const std::unique_ptr<aiScene> scene(two_box_scene());
  Assimp::Exporter exporter;
  const auto file = dir / (std::string("boxes.") + ext);
  ASSERT_EQ(exporter.Export(scene.get(), format_id, file.string()), AI_SUCCESS)
      << exporter.GetErrorString();
  const LoadedModel loaded = load_model(file);
  const MeshReport r = validate(loaded.mesh);
  EXPECT_EQ(r.triangles, 24u) << format_id;
  EXPECT_EQ(r.components, 2u) << format_id;
  EXPECT_TRUE(r.closed()) << format_id;
  EXPECT_NEAR(r.bbox.min.x(), 0.0, 1e-5) << format_id;
  EXPECT_NEAR(r.bbox.max.x(), 11.0, 1e-5) << format_id;  // the second box moved by its node
  EXPECT_NEAR(r.volume, 2.0, 1e-4) << format_id;
}

INSTANTIATE_TEST_SUITE_P(Assimp, ExportedFormats,
                         ::testing::Values(std::pair{"obj", "obj"}, std::pair{"stl", "stl"},
                                           std::pair{"stlb", "stl"}, std::pair{"ply", "ply"},
                                           std::pair{"plyb", "ply"}, std::pair{"collada", "dae"},
                                           std::pair{"gltf2", "gltf"}, std::pair{"glb2", "glb"},
                                           std::pair{"fbxa", "fbx"}));

TEST(LoadModel, obj_with_mtl_loads_uvs_and_texture) {
  const auto dir = test::temp_dir("obj-mtl");
  Image tex;
  tex.width = 8;
  tex.height = 4;
  tex.rgba.resize(8 * 4 * 4);
  for (std::size_t i = 0; i < tex.rgba.size(); i += 4) tex.rgba[i] = 255, tex.rgba[i + 3] = 255;
  write_image(dir / "red.png", tex);
  test::write_file(dir / "quad.mtl", "newmtl paint\nKd 1 1 1\nmap_Kd red.png\n");
  test::write_file(dir / "quad.obj",
                   "mtllib quad.mtl\nusemtl paint\n"
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                   "f 1/1 2/2 3/3 4/4\n");  // a quad: triangulated on load
  const LoadedModel m = load_model(dir / "quad.obj");
  ASSERT_EQ(m.mesh.triangles.size(), 2u);
  ASSERT_TRUE(m.mesh.has_uv());
  ASSERT_TRUE(m.mesh.has_texture());
  EXPECT_EQ(m.mesh.textures.at(0).width, 8);
  EXPECT_EQ(m.mesh.textures.at(0).height, 4);
  for (std::size_t t = 0; t < 2; ++t) {
    for (int k = 0; k < 3; ++k) {  // UV equals (x, y) at every corner
      const Vec3d& p = m.mesh.positions[m.mesh.triangles[t][k]];
      EXPECT_NEAR(m.mesh.corner_uvs[3 * t + k].x(), p.x(), 1e-6);
      EXPECT_NEAR(m.mesh.corner_uvs[3 * t + k].y(), p.y(), 1e-6);
    }
  }
  EXPECT_FLOAT_EQ(m.mesh.textures.at(0).sample(0.5f, 0.5f)[0], 1.f);
}

TEST(LoadModel, missing_texture_is_a_warning_not_an_error) {
  const auto dir = test::temp_dir("obj-notex");
  test::write_file(dir / "quad.mtl", "newmtl paint\nmap_Kd gone.png\n");
  test::write_file(dir / "quad.obj",
                   "mtllib quad.mtl\nusemtl paint\nv 0 0 0\nv 1 0 0\nv 1 1 0\n"
                   "vt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\n");
  const LoadedModel m = load_model(dir / "quad.obj");
  EXPECT_TRUE(m.mesh.has_uv());
  EXPECT_FALSE(m.mesh.has_texture());
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("gone.png"), std::string::npos);
}

TEST(LoadModel, texture_names_as_real_files_carry_them_are_found) {
  // A name in another case (made on Windows), a backslash folder, a %-escaped space: each found,
  // the case-insensitive match with a warning naming the file used.
  const auto dir = test::temp_dir("obj-texnames");
  Image tex;
  tex.width = tex.height = 2;
  tex.rgba.assign(2 * 2 * 4, 255);
  std::filesystem::create_directories(dir / "Maps");
  write_image(dir / "Maps" / "my skin.png", tex);
  write_image(dir / "my skin.png", tex);  // beside the model, for a path from another machine
  const std::string obj =
      "mtllib quad.mtl\nusemtl paint\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
      "f 1/1 2/2 3/3\n";
  test::write_file(dir / "quad.obj", obj);
  struct Case {
    std::string ref;
    bool case_warning;
  };
  for (const Case& c : {Case{"Maps\\my skin.png", false}, Case{"maps/MY SKIN.PNG", true},
                        Case{"Maps/my%20skin.png", false}, Case{"C:\\art\\MY SKIN.png", true}}) {
    test::write_file(dir / "quad.mtl", "newmtl paint\nmap_Kd " + c.ref + "\n");
    const LoadedModel m = load_model(dir / "quad.obj");
    EXPECT_TRUE(m.mesh.has_texture()) << c.ref;
    const bool warned =
        !m.warnings.empty() && m.warnings.back().find("in another case") != std::string::npos;
    EXPECT_EQ(warned, c.case_warning) << c.ref;
  }
  // A name no file matches in any case: a warning, no texture.
  test::write_file(dir / "quad.mtl", "newmtl paint\nmap_Kd Maps/other.png\n");
  const LoadedModel none = load_model(dir / "quad.obj");
  EXPECT_FALSE(none.mesh.has_texture());
  ASSERT_FALSE(none.warnings.empty());
  EXPECT_NE(none.warnings.back().find("not found"), std::string::npos);
}

TEST(LoadModel, gltf_with_embedded_buffer_and_texture) {
  // One triangle; its buffer and its 2x1 PNG texture (left red, right blue) both data URIs.
  const auto dir = test::temp_dir("gltf-embedded");
  Image tex;
  tex.width = 2;
  tex.height = 1;
  tex.rgba = {255, 0, 0, 255, 0, 0, 255, 255};
  write_image(dir / "tex.png", tex);
  std::ifstream png_in(dir / "tex.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(png_in)), {});
  std::filesystem::remove(dir / "tex.png");  // only the embedded copy remains
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float uv[6] = {0, 0, 1, 0, 0, 1};
  const std::uint16_t idx[3] = {0, 1, 2};
  std::string buf(reinterpret_cast<const char*>(pos), 36);
  buf.append(reinterpret_cast<const char*>(uv), 24);
  buf.append(reinterpret_cast<const char*>(idx), 6);
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
    "nodes":[{"mesh":0,"translation":[5,0,0]}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"indices":2,"material":0}]}],
    "materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],
    "textures":[{"source":0}],
    "images":[{"uri":"data:image/png;base64,)" +
                           test::base64(png) + R"("}],
    "buffers":[{"byteLength":66,"uri":"data:application/octet-stream;base64,)" +
                           test::base64(buf) + R"("}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24},
                   {"buffer":0,"byteOffset":60,"byteLength":6}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
                 {"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"},
                 {"bufferView":2,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  test::write_file(dir / "tri.gltf", gltf);
  const LoadedModel m = load_model(dir / "tri.gltf");
  ASSERT_EQ(m.mesh.triangles.size(), 1u);
  EXPECT_NEAR(m.mesh.positions[m.mesh.triangles[0][1]].x(), 6.0, 1e-6);  // node translation
  ASSERT_TRUE(m.mesh.has_uv());
  ASSERT_TRUE(m.mesh.has_texture()) << (m.warnings.empty() ? "" : m.warnings[0]);
  EXPECT_EQ(m.mesh.textures.at(0).width, 2);
  EXPECT_EQ(m.mesh.textures.at(0).height, 1);
  EXPECT_FLOAT_EQ(m.mesh.textures.at(0).sample(0.25f, 0.5f)[0], 1.f);  // red on the left
  EXPECT_FLOAT_EQ(m.mesh.textures.at(0).sample(0.75f, 0.5f)[2], 1.f);  // blue on the right
}

TEST(LoadModel, glb_with_external_texture) {
  const auto dir = test::temp_dir("glb-external");
  Image checker;
  checker.width = checker.height = 2;
  checker.rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  write_image(dir / "checker.png", checker);
  const std::unique_ptr<aiScene> scene(two_box_scene());
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene.get(), "glb2", (dir / "boxes.glb").string()), AI_SUCCESS);
  const LoadedModel m = load_model(dir / "boxes.glb");
  EXPECT_TRUE(m.mesh.has_uv());
  ASSERT_TRUE(m.mesh.has_texture()) << (m.warnings.empty() ? "" : m.warnings[0]);
  EXPECT_EQ(m.mesh.textures.at(0).width, 2);
}

TEST(LoadModel, from_memory_reads_stl) {
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  const LoadedModel m = load_model_from_memory(stl.data(), stl.size(), "stl");
  EXPECT_EQ(m.mesh.triangles.size(), 1u);
}

}  // namespace
}  // namespace lightpaint
