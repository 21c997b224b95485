// plan --export: the plan's geometry in the base frame, read back by Assimp.
#include "lightpaint/planning/plan_export.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <filesystem>
#include <map>
#include <random>

#include "lightpaint/core/shapes.hpp"

namespace lightpaint {
namespace {

TEST(PlanExport,
     the_glb_holds_the_model_path_displays_skeleton_and_backbone_where_the_plan_has_them) {
  PlanOptions o;
  o.proxy.max_triangles = 2500;
  o.optimize_evaluations = 40;
  o.speed_m_s = 0.03;
  const Mesh model = shapes::uv_sphere(50, 16, 32);  // file units: scaled to the plan's size
  const Plan plan = plan_sweep(model, o);
  const ExportScene scene = plan_export_scene(plan, model, 5);
  std::random_device rd;
  const auto file = std::filesystem::temp_directory_path() /
                    ("lightpaint-planexport-" + std::to_string(rd()) + ".glb");
  write_scene(file, scene);
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(file.string(), aiProcess_PreTransformVertices);
  ASSERT_NE(s, nullptr) << importer.GetErrorString();
  std::map<std::string, const aiMesh*> parts;
  for (unsigned i = 0; i < s->mNumMeshes; ++i) parts[s->mMeshes[i]->mName.C_Str()] = s->mMeshes[i];
  for (const char* name :
       {"model", "path", "lit_path", "display_01", "display_05", "skeleton", "backbone"})
    ASSERT_EQ(parts.count(name), 1u) << name;
  // Back from glTF's y up to the base frame's z up.
  const auto base = [](const aiVector3D& v) { return Vec3d(v.x, -v.z, v.y); };
  EXPECT_EQ(parts["model"]->mNumVertices, model.positions.size());
  EXPECT_LT(
      (base(parts["model"]->mVertices[7]) - plan.T_base_model * (model.positions[7] * plan.scale))
          .norm(),
      1e-6);
  ASSERT_EQ(parts["path"]->mNumVertices, plan.stations.size());
  for (std::size_t k = 0; k < plan.stations.size(); k += 17)
    EXPECT_LT((base(parts["path"]->mVertices[k]) -
               plan.T_base_model * plan.stations[k].T_model_display.translation())
                  .norm(),
              1e-6)
        << k;
  // Each display rectangle is the display's active area, centred on a lit station's centre.
  const aiMesh* d = parts["display_01"];
  ASSERT_EQ(d->mNumVertices, 4u);
  EXPECT_NEAR((base(d->mVertices[1]) - base(d->mVertices[0])).norm(), plan.display.width_m, 1e-6);
  EXPECT_NEAR((base(d->mVertices[3]) - base(d->mVertices[0])).norm(), plan.display.height_m, 1e-6);
  EXPECT_EQ(parts["skeleton"]->mNumFaces, plan.skeleton.edges.size());
  EXPECT_EQ(parts["backbone"]->mNumVertices, plan.backbone.points.size());
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace lightpaint
