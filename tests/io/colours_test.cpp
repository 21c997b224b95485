// Every model's colours (issue 19): texture images in the formats models carry, several
// materials per model, material base colours and vertex colours, each from a file the test
// writes, and the colour at a known contour point compared with the known texel or colour.
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Exporter.hpp>

#include <cstring>
#include <fstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/core/subdivide.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/slicer.hpp"
#include "lightpaint/slicing/texture.hpp"

#include "test_files.hpp"

namespace lightpaint {
namespace {

// A 2x1 texture: left texel red, right texel blue.
Image red_blue() {
  Image img;
  img.width = 2;
  img.height = 1;
  img.rgba = {255, 0, 0, 255, 0, 0, 255, 255};
  return img;
}

// The surface's linear colour where the plane x = `x` cuts the model (z = 0 quads), halfway
// along the first segment of the cut.
Rgba colour_at_x(const Mesh& mesh, double x) {
  const Contour c = slice(mesh, Plane{Vec3d(1, 0, 0), x});
  EXPECT_GE(c.segment_count(), 1u) << "x = " << x;
  if (c.segment_count() == 0) return {-1, -1, -1, -1};
  return segment_color(mesh, c.sources[0], 0.5f);
}

void expect_rgb(const Rgba& c, float r, float g, float b, const std::string& what) {
  EXPECT_NEAR(c[0], r, 2e-3) << what;
  EXPECT_NEAR(c[1], g, 2e-3) << what;
  EXPECT_NEAR(c[2], b, 2e-3) << what;
}

// A unit quad in z = 0 with u = x, v = y, textured with `texture` (named as `ref` in the MTL).
std::filesystem::path textured_obj(const std::filesystem::path& dir, const std::string& ref) {
  test::write_file(dir / "quad.mtl", "newmtl paint\nKd 0.8 0.8 0.8\nmap_Kd " + ref + "\n");
  return test::write_file(dir / "quad.obj",
                          "mtllib quad.mtl\nusemtl paint\n"
                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                          "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n");
}

TEST(ModelColours, tga_and_bmp_textures_are_read_and_sampled_at_the_contour) {
  for (const std::string ext : {"tga", "bmp", "png", "jpg"}) {
    const auto dir = test::temp_dir("colours-" + ext);
    write_image(dir / ("skin." + ext), red_blue());
    const LoadedModel m = load_model(textured_obj(dir, "skin." + ext));
    ASSERT_TRUE(m.mesh.has_texture()) << ext << ": " << (m.warnings.empty() ? "" : m.warnings[0]);
    EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
    // u = 0.25 is the red texel's centre, u = 0.75 the blue one's; the MTL's Kd 0.8 beside the
    // map_Kd does not darken them. JPEG is lossy: its texels are only near.
    const float tol = ext == "jpg" ? 0.1f : 0.f;
    const Rgba red = colour_at_x(m.mesh, 0.25), blue = colour_at_x(m.mesh, 0.75);
    EXPECT_NEAR(red[0], 1, 2e-3 + tol) << ext;
    EXPECT_NEAR(red[2], 0, 2e-3 + tol) << ext;
    EXPECT_NEAR(blue[0], 0, 2e-3 + tol) << ext;
    EXPECT_NEAR(blue[2], 1, 2e-3 + tol) << ext;
  }
}

TEST(ModelColours, an_upper_case_texture_name_finds_the_lower_case_file_with_a_warning) {
  const auto dir = test::temp_dir("colours-case");
  write_image(dir / "skin.tga", red_blue());
  const LoadedModel m = load_model(textured_obj(dir, "SKIN.TGA"));
  ASSERT_TRUE(m.mesh.has_texture());
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("skin.tga"), std::string::npos) << m.warnings[0];
  expect_rgb(colour_at_x(m.mesh, 0.25), 1, 0, 0, "the red texel");
}

TEST(ModelColours, each_material_of_an_obj_colours_its_own_triangles) {
  // Three quads side by side: a red|blue texture, a plain blue Kd, and a green|white texture.
  const auto dir = test::temp_dir("colours-materials");
  write_image(dir / "rb.png", red_blue());
  Image gw = red_blue();
  gw.rgba = {0, 255, 0, 255, 255, 255, 255, 255};
  write_image(dir / "gw.bmp", gw);
  test::write_file(dir / "three.mtl",
                   "newmtl first\nKd 1 1 1\nmap_Kd rb.png\n"
                   "newmtl plain\nKd 0 0 1\n"
                   "newmtl third\nKd 1 1 1\nmap_Kd gw.bmp\n");
  const LoadedModel m = load_model(
      test::write_file(dir / "three.obj",
                       "mtllib three.mtl\n"
                       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 3 0 0\nv 3 1 0\n"
                       "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                       "usemtl first\nf 1/1 2/2 3/3 4/4\n"
                       "usemtl plain\nf 2/1 5/2 6/3 3/4\n"
                       "usemtl third\nf 5/1 7/2 8/3 6/4\n"));
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
  ASSERT_EQ(m.mesh.textures.size(), 2u);
  ASSERT_EQ(m.mesh.materials.size(), 3u);
  expect_rgb(colour_at_x(m.mesh, 0.25), 1, 0, 0, "first material, red texel");
  expect_rgb(colour_at_x(m.mesh, 0.75), 0, 0, 1, "first material, blue texel");
  expect_rgb(colour_at_x(m.mesh, 1.5), 0, 0, 1, "plain material's Kd");
  expect_rgb(colour_at_x(m.mesh, 2.25), 0, 1, 0, "third material, green texel");
  expect_rgb(colour_at_x(m.mesh, 2.75), 1, 1, 1, "third material, white texel");
  // info reports each material with its triangles, and both textures as loaded.
  const nlohmann::json j = model_info_json(m, validate(m.mesh));
  ASSERT_EQ(j["materials"].size(), 3u);
  for (const auto& mat : j["materials"]) EXPECT_EQ(mat["triangles"], 2);
  ASSERT_EQ(j["textures"].size(), 2u);
  for (const auto& t : j["textures"]) EXPECT_EQ(t["status"], "loaded");
  EXPECT_TRUE(j["has_colors"].get<bool>());
}

TEST(ModelColours, the_mean_surface_colour_is_weighted_by_area) {
  // A red unit square beside a blue one three times its size: a quarter red, three quarters
  // blue, in linear light.
  const auto dir = test::temp_dir("colours-mean");
  test::write_file(dir / "two.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  const LoadedModel m = load_model(
      test::write_file(dir / "two.obj",
                       "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 4 0 0\nv 4 1 0\n"
                       "usemtl red\nf 1 2 3 4\nusemtl blue\nf 2 5 6 3\n"));
  const auto mean = mean_surface_color(m.mesh);
  EXPECT_NEAR(mean[0], 0.25, 1e-6);
  EXPECT_NEAR(mean[1], 0.0, 1e-6);
  EXPECT_NEAR(mean[2], 0.75, 1e-6);
  EXPECT_EQ(model_info_json(m, validate(m.mesh))["materials"].size(), 2u);
}

TEST(ModelColours, a_missing_or_malformed_texture_is_a_warning_and_the_base_colour_is_used) {
  const auto dir = test::temp_dir("colours-missing");
  test::write_file(dir / "quad.mtl", "newmtl paint\nKd 1 0 0\nmap_Kd gone.png\n");
  test::write_file(dir / "quad.obj",
                   "mtllib quad.mtl\nusemtl paint\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n");
  const LoadedModel missing = load_model(dir / "quad.obj");
  EXPECT_FALSE(missing.mesh.has_texture());
  EXPECT_TRUE(missing.mesh.has_colors());
  ASSERT_EQ(missing.warnings.size(), 1u);
  EXPECT_NE(missing.warnings[0].find("gone.png"), std::string::npos) << missing.warnings[0];
  EXPECT_NE(missing.warnings[0].find("material's colour"), std::string::npos);
  expect_rgb(colour_at_x(missing.mesh, 0.5), 1, 0, 0, "Kd in place of the missing texture");
  ASSERT_EQ(missing.textures.size(), 1u);
  EXPECT_EQ(missing.textures[0].status, "not found");

  // Malformed images of each kind: the warning says which file and why; the base colour stays.
  struct Bad {
    std::string name, bytes;
  };
  for (const Bad& bad : {Bad{"bad.png", "\x89PNG\r\n\x1a\n truncated"}, Bad{"bad.tga", "TGA?"},
                         Bad{"bad.bmp", "BM\x10\0\0\0"}, Bad{"bad.jpg", "\xff\xd8\xff\xe0 no"},
                         Bad{"empty.png", ""}, Bad{"text.png", "not an image at all"}}) {
    test::write_file(dir / bad.name, bad.bytes);
    EXPECT_THROW(read_image(dir / bad.name), InputError) << bad.name;
    test::write_file(dir / "quad.mtl", "newmtl paint\nKd 1 0 0\nmap_Kd " + bad.name + "\n");
    const LoadedModel m = load_model(dir / "quad.obj");
    ASSERT_EQ(m.warnings.size(), 1u) << bad.name;
    EXPECT_NE(m.warnings[0].find(bad.name), std::string::npos) << m.warnings[0];
    EXPECT_NE(m.warnings[0].find("cannot"), std::string::npos) << m.warnings[0];
    EXPECT_EQ(m.textures.at(0).status, "unreadable") << bad.name;
    expect_rgb(colour_at_x(m.mesh, 0.5), 1, 0, 0, bad.name);
  }
}

template <typename T>
void append(std::string& buf, std::initializer_list<T> values) {
  for (T v : values) buf.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// A glTF of three unit quads at x = 0, 1, 2 (one mesh each, under one node each), each with its
// own material; the second's vertices carry COLOR_0 (linear), the first's UVs map the texture.
std::string three_mesh_gltf(const std::string& materials, const std::string& png) {
  std::string buf;
  append<float>(buf, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});              // 0: positions, 48 bytes
  append<float>(buf, {0, 0, 1, 0, 1, 1, 0, 1});                          // 48: uvs, 32 bytes
  append<float>(buf, {0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 1, 0, 1});  // 80: colours, 64
  append<std::uint16_t>(buf, {0, 1, 2, 0, 2, 3});                        // 144: indices, 12
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1,2]}],
    "nodes":[{"mesh":0},{"mesh":1,"translation":[1,0,0]},{"mesh":2,"translation":[2,0,0]}],
    "meshes":[
      {"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"indices":3,"material":0}]},
      {"primitives":[{"attributes":{"POSITION":0,"COLOR_0":2},"indices":3,"material":1}]},
      {"primitives":[{"attributes":{"POSITION":0},"indices":3,"material":2}]}],
    "materials":)" +
         materials + R"(,
    "textures":[{"source":0}],
    "images":[{"uri":"data:image/png;base64,)" +
         test::base64(png) + R"("}],
    "buffers":[{"byteLength":156,"uri":"data:application/octet-stream;base64,)" +
         test::base64(buf) +
         R"("}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},
                   {"buffer":0,"byteOffset":48,"byteLength":32},
                   {"buffer":0,"byteOffset":80,"byteLength":64},
                   {"buffer":0,"byteOffset":144,"byteLength":12}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
                 {"bufferView":1,"componentType":5126,"count":4,"type":"VEC2"},
                 {"bufferView":2,"componentType":5126,"count":4,"type":"VEC4"},
                 {"bufferView":3,"componentType":5123,"count":6,"type":"SCALAR"}]})";
}

std::string png_bytes(const Image& img, const std::filesystem::path& dir) {
  write_image(dir / "t.png", img);
  std::ifstream in(dir / "t.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::filesystem::remove(dir / "t.png");
  return bytes;
}

TEST(ModelColours, gltf_meshes_keep_their_materials_base_colours_and_vertex_colours) {
  const auto dir = test::temp_dir("colours-gltf");
  // The base colour factor multiplies the texture and the vertex colours (glTF 2.0, 3.9.2).
  const std::string materials = R"([
      {"name":"textured","pbrMetallicRoughness":{"baseColorTexture":{"index":0},
                                                 "baseColorFactor":[0.5,0.5,0.5,1]}},
      {"name":"painted","pbrMetallicRoughness":{"baseColorFactor":[1,1,0.5,1]}},
      {"name":"plain","pbrMetallicRoughness":{"baseColorFactor":[0,0.25,1,1]}}])";
  test::write_file(dir / "three.gltf", three_mesh_gltf(materials, png_bytes(red_blue(), dir)));
  const LoadedModel m = load_model(dir / "three.gltf");
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
  ASSERT_EQ(m.source_meshes, 3u);
  ASSERT_EQ(m.mesh.materials.size(), 3u);
  EXPECT_TRUE(m.mesh.has_texture());
  EXPECT_TRUE(m.mesh.has_vertex_colors());
  expect_rgb(colour_at_x(m.mesh, 0.25), 0.5, 0, 0, "red texel x 0.5");
  expect_rgb(colour_at_x(m.mesh, 0.75), 0, 0, 0.5, "blue texel x 0.5");
  // COLOR_0 is linear: green on the left edge, blue on the right, mixed linearly between; times
  // (1, 1, 0.5).
  expect_rgb(colour_at_x(m.mesh, 1.25), 0, 0.75, 0.125, "vertex colours x factor");
  expect_rgb(colour_at_x(m.mesh, 2.5), 0, 0.25, 1, "the plain material's factor");
  EXPECT_EQ(m.textures.at(0).status, "embedded");
}

TEST(ModelColours, a_gltf_texture_transform_is_applied) {
  // KHR_texture_transform: the red|blue texture shifted by half its width, so u = 0.25 samples
  // the blue texel and u = 0.75 the red one.
  const auto dir = test::temp_dir("colours-transform");
  const std::string materials = R"([
      {"pbrMetallicRoughness":{"baseColorTexture":{"index":0,
        "extensions":{"KHR_texture_transform":{"offset":[0.5,0]}}}}},
      {"pbrMetallicRoughness":{}},{"pbrMetallicRoughness":{}}])";
  std::string gltf = three_mesh_gltf(materials, png_bytes(red_blue(), dir));
  gltf.insert(1, R"("extensionsUsed":["KHR_texture_transform"],)");
  test::write_file(dir / "shifted.gltf", gltf);
  const LoadedModel m = load_model(dir / "shifted.gltf");
  ASSERT_TRUE(m.mesh.has_texture());
  expect_rgb(colour_at_x(m.mesh, 0.25), 0, 0, 1, "shifted: blue");
  expect_rgb(colour_at_x(m.mesh, 0.75), 1, 0, 0, "shifted: red");
}

TEST(ModelColours, ply_vertex_and_face_colours) {
  const auto dir = test::temp_dir("colours-ply");
  // A unit quad: left vertices red, right ones blue (uchar, sRGB as files store them).
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n";
  test::write_file(dir / "v.ply", header +
                                      "element face 1\nproperty list uchar int vertex_indices\n"
                                      "end_header\n0 0 0 255 0 0\n1 0 0 0 0 255\n"
                                      "1 1 0 0 0 255\n0 1 0 255 0 0\n4 0 1 2 3\n");
  const LoadedModel v = load_model(dir / "v.ply");
  ASSERT_TRUE(v.mesh.has_vertex_colors());
  EXPECT_TRUE(v.mesh.has_colors());
  // Linear light mixes linearly: a quarter of the way from red to blue.
  expect_rgb(colour_at_x(v.mesh, 0.25), 0.75, 0, 0.25, "vertex colours mixed");
  // Colours on the face element (MeshLab's per-face colour), sRGB 128 grey.
  test::write_file(dir / "f.ply",
                   "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
                   "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 128 128 128\n");
  const LoadedModel f = load_model(dir / "f.ply");
  const float grey = srgb_to_linear(128.f / 255);
  expect_rgb(colour_at_x(f.mesh, 0.5), grey, grey, grey, "face colour");
}

TEST(ModelColours, a_meshlab_ply_names_its_texture_in_a_comment) {
  const auto dir = test::temp_dir("colours-plytex");
  write_image(dir / "scan.png", red_blue());
  test::write_file(dir / "scan.ply",
                   "ply\nformat ascii 1.0\ncomment TextureFile scan.png\nelement vertex 4\n"
                   "property float x\nproperty float y\nproperty float z\nproperty float s\n"
                   "property float t\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n");
  const LoadedModel m = load_model(dir / "scan.ply");
  ASSERT_TRUE(m.mesh.has_texture()) << (m.warnings.empty() ? "" : m.warnings[0]);
  expect_rgb(colour_at_x(m.mesh, 0.25), 1, 0, 0, "red texel");
  expect_rgb(colour_at_x(m.mesh, 0.75), 0, 0, 1, "blue texel");
}

TEST(ModelColours, a_coff_keeps_its_vertex_colours) {
  // The bundled dino is a COFF painted sRGB 192 grey all over.
  const LoadedModel m = load_model(std::string(LIGHTPAINT_TEST_DATA) + "/dino.off");
  ASSERT_TRUE(m.mesh.has_vertex_colors());
  const auto mean = mean_surface_color(m.mesh);
  for (double c : mean) EXPECT_NEAR(c, srgb_to_linear(192.f / 255), 1e-4);
  // Reals in [0, 1] and an alpha-less colour are read too.
  const auto dir = test::temp_dir("colours-coff");
  test::write_file(dir / "t.off", "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 1 0 0\n0 1 0 1 0 0\n3 0 1 2\n");
  expect_rgb(colour_at_x(load_model(dir / "t.off").mesh, 0.5), 1, 0, 0, "real-valued COFF");
  test::write_file(dir / "bad.off", "COFF\n3 1 0\n0 0 0 1\n1 0 0 1 0 0\n0 1 0 1 0 0\n3 0 1 2\n");
  EXPECT_THROW(load_model(dir / "bad.off"), InputError);
}

// A scene of one unit quad in z = 0 whose UVs equal (x, y), its material's diffuse texture
// named `texture`.
void quad_scene(aiScene& scene, const char* texture) {
  const Mesh quad = shapes::textured_quad();
  scene.mRootNode = new aiNode("root");
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial };
  scene.mNumMaterials = 1;
  aiString tex(texture);
  scene.mMaterials[0]->AddProperty(&tex, AI_MATKEY_TEXTURE_DIFFUSE(0));
  scene.mMeshes = new aiMesh* [1] { new aiMesh };
  scene.mNumMeshes = 1;
  aiMesh& m = *scene.mMeshes[0];
  m.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m.mNumVertices = 4;
  m.mVertices = new aiVector3D[4];
  m.mTextureCoords[0] = new aiVector3D[4];
  m.mNumUVComponents[0] = 2;
  for (unsigned v = 0; v < 4; ++v) {
    const Vec3d& p = quad.positions[v];
    m.mVertices[v] = m.mTextureCoords[0][v] = aiVector3D(float(p.x()), float(p.y()), 0);
  }
  m.mNumFaces = 2;
  m.mFaces = new aiFace[2];
  for (unsigned f = 0; f < 2; ++f) {
    m.mFaces[f].mNumIndices = 3;
    m.mFaces[f].mIndices = new unsigned[3];
    for (unsigned k = 0; k < 3; ++k) m.mFaces[f].mIndices[k] = quad.triangles[f][k];
  }
}

TEST(ModelColours, a_collada_model_keeps_its_tga_texture) {
  // The issue's duck: a Collada file whose texture is a .tga, here named in upper case.
  const auto dir = test::temp_dir("colours-dae");
  write_image(dir / "duck.tga", red_blue());
  aiScene scene;
  quad_scene(scene, "DUCK.TGA");
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(&scene, "collada", (dir / "duck.dae").string()), AI_SUCCESS);
  const LoadedModel loaded = load_model(dir / "duck.dae");
  ASSERT_TRUE(loaded.mesh.has_texture()) << (loaded.warnings.empty() ? "" : loaded.warnings[0]);
  expect_rgb(colour_at_x(loaded.mesh, 0.25), 1, 0, 0, "red texel");
  expect_rgb(colour_at_x(loaded.mesh, 0.75), 0, 0, 1, "blue texel");
}

TEST(ModelColours, an_embedded_tga_texture_is_decoded) {
  // As an FBX or a GLB carries a TGA inside it: the texture's bytes in the file, named "*0".
  const auto dir = test::temp_dir("colours-embedded");
  write_image(dir / "t.tga", red_blue());
  std::ifstream in(dir / "t.tga", std::ios::binary);
  const std::string tga((std::istreambuf_iterator<char>(in)), {});
  aiScene scene;
  quad_scene(scene, "*0");
  scene.mTextures = new aiTexture* [1] { new aiTexture };
  scene.mNumTextures = 1;
  aiTexture& t = *scene.mTextures[0];
  t.mWidth = static_cast<unsigned>(tga.size());  // compressed: mHeight 0, mWidth bytes
  t.mHeight = 0;
  std::strcpy(t.achFormatHint, "tga");
  t.pcData = reinterpret_cast<aiTexel*>(new char[tga.size()]);
  std::memcpy(t.pcData, tga.data(), tga.size());
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(&scene, "glb2", (dir / "quad.glb").string()), AI_SUCCESS);
  std::filesystem::remove(dir / "t.tga");
  const LoadedModel loaded = load_model(dir / "quad.glb");
  ASSERT_TRUE(loaded.mesh.has_texture()) << (loaded.warnings.empty() ? "" : loaded.warnings[0]);
  EXPECT_EQ(loaded.textures.at(0).status, "embedded");
  expect_rgb(colour_at_x(loaded.mesh, 0.25), 1, 0, 0, "red texel");
  expect_rgb(colour_at_x(loaded.mesh, 0.75), 0, 0, 1, "blue texel");
}

TEST(ModelColours, subdivision_keeps_materials_and_vertex_colours) {
  Mesh quad = shapes::textured_quad();
  quad.corner_colors.assign(6, Rgba{0, 1, 0, 1});
  quad.materials = {Material{}, Material{}};
  quad.materials[1].color = {1, 0, 0, 1};
  quad.materials[1].has_color = true;
  quad.materials[1].vertex_colors = false;
  quad.triangle_materials = {0, 1};
  const Mesh fine = loop_subdivide(quad);
  ASSERT_EQ(fine.triangle_materials.size(), 8u);
  ASSERT_EQ(fine.corner_colors.size(), 24u);
  for (std::size_t t = 0; t < 8; ++t) {
    const Rgba c = surface_color(fine, t, {1.f / 3, 1.f / 3, 1.f / 3});
    if (t < 4)
      expect_rgb(c, 0, 1, 0, "vertex colours");
    else
      expect_rgb(c, 1, 0, 0, "material colour");
  }
}

TEST(ModelColours, a_model_without_colours_has_none_and_its_default_material_adds_none) {
  const auto dir = test::temp_dir("colours-none");
  const LoadedModel m = load_model(test::write_file(
      dir / "plain.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n"));  // Assimp's default material
  EXPECT_FALSE(m.mesh.has_colors());
  expect_rgb(colour_at_x(m.mesh, 0.5), 1, 1, 1, "white without colours");
}

}  // namespace
}  // namespace lightpaint
