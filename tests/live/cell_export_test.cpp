// The rehearsal as an animated glTF (program --export): read back by Assimp, the arm's joints at
// every keyframe are the program's (run on an ideal arm) and the animation lasts the program.
#include <gtest/gtest.h>

#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <map>

#include "../robot/robot_test_util.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/live/cell_export.hpp"
#include "lightpaint/robot/urscript.hpp"

namespace lightpaint {
namespace {
namespace fs = std::filesystem;

TEST(CellExport, assimp_reads_the_programs_joints_at_every_keyframe_and_its_duration) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  const SweepInput in = test::sweep_input(plan);
  const Script script = write_urscript(sw, ScriptOptions{});
  const test::IdealArm played = test::run_ideal(script.text, sw.sample_dt);
  const std::size_t settle = 1 + static_cast<std::size_t>(std::lround(0.5 / sw.sample_dt));

  const auto links = ur_link_meshes(sw.arm, fs::path(LIGHTPAINT_TEST_DATA) / "ur");
  for (const Mesh& m : links) ASSERT_GT(m.triangles.size(), 50u);
  const CellExport ce = cell_export(sw, in, test::e2e_options(), links, ExportScene{});
  const fs::path file = fs::temp_directory_path() / "lightpaint_cell_export.glb";
  write_scene(file, ce.scene);

  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(file.string(), 0);
  ASSERT_TRUE(s) << importer.GetErrorString();
  ASSERT_EQ(s->mNumAnimations, 1u);
  const aiAnimation* an = s->mAnimations[0];
  const double tps = an->mTicksPerSecond > 0 ? an->mTicksPerSecond : 1;
  // The program lasts its half second of settling and the sweep (the ideal arm's periods after
  // the approach's one).
  const double program_s = static_cast<double>(played.periods.size() - 1) * sw.sample_dt;
  EXPECT_NEAR(an->mDuration / tps, program_s, 0.01 * program_s);
  EXPECT_NEAR(ce.duration_s, program_s, 0.01 * program_s);

  const std::array<Pose, kArmLinks> origins = link_joint_origins(sw.arm);
  std::map<std::string, const aiNodeAnim*> by_node;
  for (unsigned c = 0; c < an->mNumChannels; ++c)
    by_node[an->mChannels[c]->mNodeName.C_Str()] = an->mChannels[c];
  double worst = 0;
  std::size_t keys = 0;
  for (int j = 0; j < 6; ++j) {
    const std::string name = "arm " + std::string(link_name(j + 1));
    ASSERT_TRUE(by_node.count(name)) << name;
    const aiNodeAnim* ch = by_node[name];
    ASSERT_EQ(ch->mNumRotationKeys, ce.keyframes) << name;
    keys = ch->mNumRotationKeys;
    for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) {
      const aiQuatKey& key = ch->mRotationKeys[k];
      const Eigen::Quaterniond q(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z);
      // The node turns by R_origin Rz(q): the joint is the angle of R_origin^T R about z.
      const Mat3d Rz = origins[static_cast<std::size_t>(j + 1)].linear().transpose() *
                       q.normalized().toRotationMatrix();
      const double angle = std::atan2(Rz(1, 0), Rz(0, 0));
      // The program's joints at that time: the ideal arm's period (settling first).
      const double t = key.mTime / tps;
      const auto period = static_cast<std::size_t>(std::lround(t / sw.sample_dt));
      const Joints& program =
          period < settle ? played.periods[settle - 1].q : played.periods[period].q;
      const double d = std::remainder(angle - program[static_cast<std::size_t>(j)], 2 * M_PI);
      worst = std::max(worst, std::abs(d));
    }
  }
  EXPECT_GT(keys, 100u);
  EXPECT_LT(worst, 0.001);
  // The light: on while the register says lit (STEP keys of its scale).
  const aiNodeAnim* light = by_node["display light (lit)"];
  ASSERT_TRUE(light);
  ASSERT_EQ(light->mNumScalingKeys, 3u);  // dark, lit, dark
  EXPECT_EQ(light->mScalingKeys[1].mValue.x, 1.f);
  double lit_start = 0;
  for (const SweepSample& x : sw.samples)
    if (x.lit) {
      lit_start = x.t;
      break;
    }
  EXPECT_NEAR(light->mScalingKeys[1].mTime / tps, 0.5 + lit_start, 1e-4);
  // The arm's meshes, the display, the obstacles' boxes, all there.
  for (const char* n : {"arm base", "arm wrist 3", "display body", "display light (lit)"})
    EXPECT_TRUE(s->mRootNode->FindNode(n)) << n;
}

TEST(CellExport, in_kinetic_mode_the_camera_rides_the_flange_and_the_fixed_display_lights) {
  const Plan plan = test::arc_plan();
  SweepInput in = test::sweep_input(plan);
  in.mode = SweepMode::kinetic;
  in.T_base_display_fixed.translation() = Vec3d(0.5, -0.3, 0.4);
  in.T_base_camera_virtual.linear() =
      Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitY()).toRotationMatrix();
  in.T_base_camera_virtual.translation() = Vec3d(0.1, 0.15, 0.35);
  SweepOptions o = test::e2e_options();
  o.floor_m = -10;
  const Sweep sw = plan_robot_sweep(ur_arm("ur10e"), in, o);
  const auto links = ur_link_meshes(sw.arm, fs::path(LIGHTPAINT_TEST_DATA) / "ur");
  const CellExport ce = cell_export(sw, in, o, links, ExportScene{});
  bool camera = false, fixed_light = false;
  int fixed = -1;
  for (std::size_t i = 0; i < ce.scene.parts.size(); ++i) {
    const ExportPart& p = ce.scene.parts[i];
    camera = camera || (p.name == "camera body" && p.parent >= 0);
    if (p.name == "fixed display") fixed = static_cast<int>(i);
    fixed_light = fixed_light || (p.name == "fixed display light (lit)" && p.parent == fixed);
  }
  EXPECT_TRUE(camera);
  ASSERT_GE(fixed, 0);
  EXPECT_TRUE(fixed_light);
  EXPECT_TRUE(
      ce.scene.parts[static_cast<std::size_t>(fixed)].local.isApprox(in.T_base_display_fixed));
  // The light's channel drives that part.
  const ExportChannel& light = ce.scene.animations[0].channels.back();
  EXPECT_EQ(ce.scene.parts[static_cast<std::size_t>(light.part)].name, "fixed display light (lit)");
}

TEST(CellExport, a_missing_arm_description_is_an_input_error) {
  EXPECT_THROW(ur_link_meshes(ur_arm("ur10e"), fs::temp_directory_path() / "no-such-ur-data"),
               InputError);
}

}  // namespace
}  // namespace lightpaint
