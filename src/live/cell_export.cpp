#include "lightpaint/live/cell_export.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/kinetic.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/robot/collision.hpp"

namespace lightpaint {

namespace {
namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

std::string read_text(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw InputError("cannot read " + path.string() + ": UR's arm description is missing");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

double yaml_number(const std::string& text, const std::string& section, const std::string& key,
                   const fs::path& file) {
  const std::size_t s = text.find(section + ":");
  const std::size_t k = s == std::string::npos ? s : text.find(key + ":", s);
  if (k == std::string::npos) throw InputError(file.string() + ": no " + section + "." + key);
  std::istringstream in(text.substr(k + key.size() + 1));
  double v = 0;
  in >> v;
  return v;
}

Pose urdf_origin(const Vec3d& xyz, double r, double p, double y) {
  Pose T = Pose::Identity();
  T.translation() = xyz;
  T.linear() = (Eigen::AngleAxisd(y, Vec3d::UnitZ()) * Eigen::AngleAxisd(p, Vec3d::UnitY()) *
                Eigen::AngleAxisd(r, Vec3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

// visual_parameters.yaml names each link's collision mesh (the UR16e shares some of the
// UR10e's): meshes/<arm>/collision/<file>.
fs::path mesh_file(const fs::path& root, const std::string& vis, const std::string& link) {
  const std::size_t at = vis.find("\n  " + link + ":");
  const std::size_t col = at == std::string::npos ? at : vis.find("collision:", at);
  const std::size_t path = col == std::string::npos ? col : vis.find("path:", col);
  if (path == std::string::npos) throw InputError("no collision mesh named for " + link);
  std::istringstream in(vis.substr(path + 5));
  std::string rel;
  in >> rel;
  const std::size_t c = rel.rfind("/collision/");
  const std::size_t a = c == std::string::npos ? c : rel.rfind('/', c - 1);
  if (a == std::string::npos) throw InputError("a collision mesh path without its arm: " + rel);
  return root / rel.substr(a + 1, c - a - 1) / "collision" / rel.substr(c + 11);
}

ExportPart box_part(const std::string& name, const Box& b, std::array<float, 4> rgba) {
  ExportPart p;
  p.name = name;
  for (const Vec3d& c : b.corners()) p.points.push_back(c);
  // Corners by bit: x = bit 0, y = bit 1, z = bit 2; two triangles per face.
  static const std::uint32_t f[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                         {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                         {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& t : f) p.triangles.push_back({t[0], t[1], t[2]});
  p.rgba = rgba;
  return p;
}

std::array<float, 4> quaternion(const Mat3d& R) {
  const Eigen::Quaterniond q(R);
  return {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()),
          static_cast<float>(q.w())};
}

}  // namespace

std::array<Mesh, kArmLinks> ur_link_meshes(const URArm& arm, const fs::path& root) {
  static const char* links[kArmLinks] = {"base",    "shoulder", "upper_arm", "forearm",
                                         "wrist_1", "wrist_2",  "wrist_3"};
  const fs::path phys_file = root / arm.name / "physical_parameters.yaml";
  const fs::path vis_file = root / arm.name / "visual_parameters.yaml";
  const std::string phys = read_text(phys_file), vis = read_text(vis_file);
  const double so = yaml_number(phys, "offsets", "shoulder_offset", phys_file);
  const double eo = yaml_number(phys, "offsets", "elbow_offset", phys_file);
  const Pose origin[kArmLinks] = {
      urdf_origin({0, 0, 0}, 0, 0, kPi),
      urdf_origin({0, 0, 0}, 0, 0, kPi),
      urdf_origin({0, 0, so}, kPi / 2, 0, -kPi / 2),
      urdf_origin({0, 0, eo}, kPi / 2, 0, -kPi / 2),
      urdf_origin({0, 0, yaml_number(vis, "wrist_1", "visual_offset", vis_file)}, kPi / 2, 0, 0),
      urdf_origin({0, 0, yaml_number(vis, "wrist_2", "visual_offset", vis_file)}, 0, 0, 0),
      urdf_origin({0, 0, yaml_number(vis, "wrist_3", "visual_offset", vis_file)}, kPi / 2, 0, 0)};
  std::array<Mesh, kArmLinks> out;
  for (int l = 0; l < kArmLinks; ++l) {
    Mesh& m = out[static_cast<std::size_t>(l)];
    m = load_model(mesh_file(root, vis, links[l])).mesh;
    for (Vec3d& p : m.positions) p = origin[l] * p;
  }
  return out;
}

CellExport cell_export(const Sweep& sw, const SweepInput& in, const SweepOptions& so,
                       const std::array<Mesh, kArmLinks>& links, const ExportScene& plan_parts,
                       const CellExportOptions& eo) {
  if (sw.samples.size() < 2) throw InputError("the sweep has no motion to export");
  if (!(eo.keyframe_hz > 0 && eo.keyframe_hz <= 1000))
    throw InputError("the export's keyframe rate must be 0-1000 Hz");
  CellExport out;
  ExportScene& sc = out.scene;
  // The arm: a node per link, each hanging from the one before, turned by its joint.
  const std::array<Pose, kArmLinks> origins = link_joint_origins(sw.arm);
  const std::array<float, 4> arm_grey{0.72f, 0.74f, 0.78f, 1.f}, arm_blue{0.25f, 0.45f, 0.75f, 1.f};
  for (int l = 0; l < kArmLinks; ++l) {
    ExportPart p;
    p.name = "arm " + std::string(link_name(l));
    p.parent = l - 1;
    p.local = origins[static_cast<std::size_t>(l)];
    const Mesh& m = links[static_cast<std::size_t>(l)];
    p.points = m.positions;
    p.triangles = m.triangles;
    p.rgba = l % 2 ? arm_blue : arm_grey;
    sc.parts.push_back(std::move(p));
  }
  ExportPart flange;
  flange.name = "flange (tool0)";
  flange.parent = kWrist3;
  flange.local = T_wrist3_flange();
  sc.parts.push_back(flange);
  const int flange_part = static_cast<int>(sc.parts.size()) - 1;
  ExportPart tool;
  tool.name = in.mode == SweepMode::kinetic ? "camera (the tool)" : "display (the tool)";
  tool.parent = flange_part;
  tool.local = sw.T_ee_tool;
  sc.parts.push_back(tool);
  const int tool_part = static_cast<int>(sc.parts.size()) - 1;
  // The light: the display's active area, just in front of its screen (the screen faces the
  // display frame's -z), shown only while lit.
  const auto light_quad = [&](int parent, const std::string& name) {
    ExportPart q;
    q.name = name;
    q.parent = parent;
    const double w = 0.5 * in.display.width_m, h = 0.5 * in.display.height_m, z = -0.0005;
    q.points = {Vec3d(-w, -h, z), Vec3d(w, -h, z), Vec3d(w, h, z), Vec3d(-w, h, z)};
    q.triangles = {{0, 2, 1}, {0, 3, 2}};
    q.rgba = {1, 1, 1, 1};
    q.emissive = {1, 1, 1};
    return q;
  };
  const CollisionScene cell = sweep_scene(in, so);
  int light_part = -1;
  if (in.mode == SweepMode::light_painting) {
    for (const NamedBox& b : cell.tool)
      sc.parts.push_back(box_part("display body", transformed(sw.T_ee_tool.inverse(), b.box),
                                  {0.08f, 0.08f, 0.09f, 1.f}));
    sc.parts.back().parent = tool_part;
    sc.parts.push_back(light_quad(tool_part, "display light (lit)"));
    light_part = static_cast<int>(sc.parts.size()) - 1;
  } else {
    for (const NamedBox& b : cell.tool)
      sc.parts.push_back(box_part("camera body", transformed(sw.T_ee_tool.inverse(), b.box),
                                  {0.1f, 0.1f, 0.1f, 1.f}));
    sc.parts.back().parent = tool_part;
    ExportPart fixed;
    fixed.name = "fixed display";
    fixed.local = in.T_base_display_fixed;
    sc.parts.push_back(fixed);
    const int fixed_part = static_cast<int>(sc.parts.size()) - 1;
    sc.parts.push_back(light_quad(fixed_part, "fixed display light (lit)"));
    light_part = static_cast<int>(sc.parts.size()) - 1;
  }
  for (const NamedBox& b : cell.obstacles)
    sc.parts.push_back(box_part(b.name, b.box, {0.55f, 0.45f, 0.35f, 1.f}));
  for (const ExportPart& p : plan_parts.parts)
    if (p.name.rfind("display_", 0) != 0) sc.parts.push_back(p);

  // The animation: the joints at the keyframes (the sweep's samples every 1 / keyframe_hz, and
  // at each lit change), the light's scale stepping between 0 and 1 with register 24.
  ExportAnimation an;
  an.name = "sweep";
  std::vector<ExportChannel> joint_channels(6);
  for (int j = 0; j < 6; ++j) joint_channels[static_cast<std::size_t>(j)].part = j + 1;
  ExportChannel light;
  light.part = light_part;
  light.path = ExportChannel::scale;
  light.step = true;
  const auto every = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(1 / (eo.keyframe_hz * sw.sample_dt))));
  const auto key = [&](double t, const Joints& q) {
    out.times.push_back(t);
    out.joints.push_back(q);
    for (int j = 0; j < 6; ++j) {
      ExportChannel& c = joint_channels[static_cast<std::size_t>(j)];
      c.times.push_back(static_cast<float>(t));
      const Pose& o = origins[static_cast<std::size_t>(j + 1)];
      c.values.push_back(quaternion(
          o.linear() *
          Eigen::AngleAxisd(q[static_cast<std::size_t>(j)], Vec3d::UnitZ()).toRotationMatrix()));
    }
  };
  key(0, sw.samples.front().q);
  light.times.push_back(0);
  light.values.push_back({0, 0, 0, 0});
  for (std::size_t k = 0; k < sw.samples.size(); ++k) {
    const SweepSample& s = sw.samples[k];
    const bool change = k > 0 && s.lit != sw.samples[k - 1].lit;
    if (k % every == 0 || change || k + 1 == sw.samples.size()) key(eo.settle_s + s.t, s.q);
    if (change) {
      const float v = s.lit ? 1.f : 0.f;
      light.times.push_back(static_cast<float>(eo.settle_s + s.t));
      light.values.push_back({v, v, v, 0});
    }
  }
  for (ExportChannel& c : joint_channels) an.channels.push_back(std::move(c));
  an.channels.push_back(std::move(light));
  sc.animations.push_back(std::move(an));
  out.duration_s = eo.settle_s + sw.samples.back().t;
  out.keyframes = out.times.size();
  return out;
}

CellExport export_cell(const fs::path& plan_path, const Sweep& sw, const SweepInput& in,
                       const SweepOptions& so, const fs::path& ur_data, std::string& warning) {
  ExportScene parts;
  ExportPart path{"tool path", {}, {}, {}, {0.9f, 0.2f, 0.1f, 1.f}};
  ExportPart lit{"lit path", {}, {}, {}, {1.f, 0.8f, 0.f, 1.f}};
  for (const SweepSample& s : sw.samples) {
    path.points.push_back(s.T_base_tool.translation());
    if (s.lit) lit.points.push_back(s.T_base_tool.translation());
  }
  path.lines = polyline_segments(path.points.size(), false);
  lit.lines = polyline_segments(lit.points.size(), false);
  parts.parts.push_back(std::move(path));
  if (!lit.lines.empty()) parts.parts.push_back(std::move(lit));
  if (!is_kinetic_file(plan_path)) {
    const PlanFile pf = read_plan(plan_path);
    try {
      const Mesh model = load_model(pf.model_file).mesh;
      ExportPart m{"model", {}, model.triangles, {}, {0.75f, 0.75f, 0.75f, 1.f}};
      for (const Vec3d& p : model.positions) m.points.push_back(pf.T_base_model * (p * pf.scale));
      parts.parts.push_back(std::move(m));
    } catch (const Error& e) {
      warning = "the model " + pf.model_file + " is left out of the export: " + e.what();
    }
  }
  return cell_export(sw, in, so, ur_link_meshes(sw.arm, ur_data), parts);
}

}  // namespace lightpaint
