#include "lightpaint/planning/plan_export.hpp"

#include <algorithm>

#include "lightpaint/core/text.hpp"

namespace lightpaint {

ExportScene plan_export_scene(const Plan& plan, const Mesh& model, int displays) {
  ExportScene scene;
  const Pose& B = plan.T_base_model;
  ExportPart m{"model", {}, model.triangles, {}, {0.75f, 0.75f, 0.75f, 1.f}};
  m.points.reserve(model.positions.size());
  for (const Vec3d& p : model.positions) m.points.push_back(B * (p * plan.scale));
  scene.parts.push_back(std::move(m));

  ExportPart path{"path", {}, {}, {}, {0.9f, 0.2f, 0.1f, 1.f}};
  ExportPart lit{"lit_path", {}, {}, {}, {1.f, 0.8f, 0.f, 1.f}};
  std::vector<std::size_t> lit_stations;
  for (std::size_t k = 0; k < plan.stations.size(); ++k) {
    const Vec3d c = B * plan.stations[k].T_model_display.translation();
    path.points.push_back(c);
    if (plan.stations[k].lit) lit.points.push_back(c), lit_stations.push_back(k);
  }
  path.lines = polyline_segments(path.points.size(), false);
  lit.lines = polyline_segments(lit.points.size(), false);
  scene.parts.push_back(std::move(path));
  if (!lit.lines.empty()) scene.parts.push_back(std::move(lit));

  const double w = plan.display.width_m / 2, h = plan.display.height_m / 2;
  const int n = std::min<int>(displays, static_cast<int>(lit_stations.size()));
  for (int i = 0; i < n; ++i) {
    const std::size_t k =
        lit_stations[n == 1 ? 0
                            : static_cast<std::size_t>(i) * (lit_stations.size() - 1) / (n - 1)];
    const Pose T = B * plan.stations[k].T_model_display;
    ExportPart d{
        format_text("display_%02d", i + 1), {}, {{0, 1, 2}, {0, 2, 3}}, {}, {0.1f, 0.4f, 1.f, 1.f}};
    for (const Vec3d& corner : {Vec3d(-w, -h, 0), Vec3d(w, -h, 0), Vec3d(w, h, 0), Vec3d(-w, h, 0)})
      d.points.push_back(T * corner);
    scene.parts.push_back(std::move(d));
  }

  if (!plan.skeleton.edges.empty()) {
    ExportPart s{"skeleton", {}, {}, plan.skeleton.edges, {0.1f, 0.8f, 0.2f, 1.f}};
    for (const Vec3d& p : plan.skeleton.points) s.points.push_back(B * p);
    scene.parts.push_back(std::move(s));
  }
  if (plan.backbone.points.size() >= 2) {
    ExportPart b{"backbone", {}, {}, {}, {0.8f, 0.1f, 0.8f, 1.f}};
    for (const Vec3d& p : plan.backbone.points) b.points.push_back(B * p);
    b.lines = polyline_segments(b.points.size(), false);
    scene.parts.push_back(std::move(b));
  }
  return scene;
}

ExportScene contour_export_scene(const Contour& contour) {
  ExportScene scene;
  for (std::size_t i = 0; i < contour.size(); ++i) {
    const Contour::Range& r = contour.polylines[i];
    ExportPart p{format_text("polyline_%03zu", i + 1), {}, {}, {}, {1.f, 0.85f, 0.2f, 1.f}};
    p.points.assign(contour.points.begin() + r.begin, contour.points.begin() + r.end);
    p.lines = polyline_segments(p.points.size(), r.closed);
    scene.parts.push_back(std::move(p));
  }
  return scene;
}

}  // namespace lightpaint
