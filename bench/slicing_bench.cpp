// Slicing benchmarks: every method at every mesh size, with CGAL's Polygon_mesh_slicer measured
// in the same run as the anchor (../shared/reference/slicing.md). Release build, one thread.
//
// Meshes: the sample models, and the reference's sizes made from the bundled dragon: subdivided
// once (80k), decimated by CGAL's edge collapse to exactly 52,000 triangles, then Loop-subdivided
// 1, 2 and 3 times (208k, 832k, 3.33M).
//
// Planes: "random" as in the reference (unit normal from a 3D Gaussian, offset uniform between
// the extreme vertices along it, 100 planes); "sweep": the consecutive planes of a display sweep,
// the model scaled to 200 mm and planes 0.2 mm apart while the normal turns 45 degrees.
// Each benchmark iteration slices and stitches one plane; the reported time is the mean per
// plane; counters give the median and 95th percentile per plane and the triangles crossed.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>

#include "lightpaint/core/mesh_topology.hpp"
#include "lightpaint/core/subdivide.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/render/frame.hpp"
#include "lightpaint/slicing/octree.hpp"
#include "lightpaint/slicing/plane_sets.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace {

using namespace lightpaint;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
using Clock = std::chrono::steady_clock;

SurfaceMesh to_cgal(const Mesh& mesh) {
  const WeldedVertices w = weld_by_position(mesh.positions);
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  for (const Vec3d& p : w.unique) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const Triangle& t : mesh.triangles) sm.add_face(v[w.id[t[0]]], v[w.id[t[1]]], v[w.id[t[2]]]);
  return sm;
}

Mesh from_cgal(const SurfaceMesh& sm) {
  Mesh m;
  std::map<SurfaceMesh::Vertex_index, std::uint32_t> id;
  for (auto v : sm.vertices()) {
    const K::Point_3& p = sm.point(v);
    id[v] = static_cast<std::uint32_t>(m.positions.size());
    m.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    Triangle t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = id[v];
    m.triangles.push_back(t);
  }
  return m;
}

Mesh dragon_52k() {
  SurfaceMesh sm = to_cgal(loop_subdivide(
      load_model(std::string(LIGHTPAINT_DATA_DIR) + "/ChineseDragon-10kv.off").mesh));
  namespace SMS = CGAL::Surface_mesh_simplification;
  // The stop predicate counts edges: a closed-ish mesh has 3/2 edges per face.
  SMS::edge_collapse(sm, SMS::Count_stop_predicate<SurfaceMesh>(52000 * 3 / 2));
  sm.collect_garbage();
  return from_cgal(sm);
}

const Mesh& mesh(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Mesh>> cache;
  auto& slot = cache[name];
  if (!slot) {
    if (name == "triceratops" || name == "dragon") {
      const std::string file = name == "dragon" ? "ChineseDragon-10kv.off" : "triceratops.off";
      slot = std::make_unique<Mesh>(load_model(std::string(LIGHTPAINT_DATA_DIR) + "/" + file).mesh);
    } else if (name == "dragon52k") {
      slot = std::make_unique<Mesh>(dragon_52k());
    } else if (name == "dragon208k") {
      slot = std::make_unique<Mesh>(loop_subdivide(mesh("dragon52k")));
    } else if (name == "dragon832k") {
      slot = std::make_unique<Mesh>(loop_subdivide(mesh("dragon208k")));
    } else if (name == "dragon3.3M") {
      slot = std::make_unique<Mesh>(loop_subdivide(mesh("dragon832k")));
    }
  }
  return *slot;
}

const char* const kMeshes[] = {"triceratops", "dragon",     "dragon52k",
                               "dragon208k",  "dragon832k", "dragon3.3M"};

template <typename SliceOne>
void run_planes(benchmark::State& state, const std::vector<Plane>& planes, SliceOne&& slice_one) {
  std::vector<double> times;
  times.reserve(planes.size());
  std::size_t i = 0, crossed = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    crossed += slice_one(planes[i]);
    times.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    if (++i == planes.size()) i = 0;
  }
  std::sort(times.begin(), times.end());
  state.counters["median_us"] = times[times.size() / 2];
  state.counters["p95_us"] = times[std::min(times.size() - 1, times.size() * 95 / 100)];
  state.counters["crossed"] = static_cast<double>(crossed) / static_cast<double>(times.size());
}

void slice_ours(benchmark::State& state, const std::string& name, SlicerOptions options,
                bool sweep) {
  const Mesh& m = mesh(name);
  Slicer slicer(m, options);
  const std::vector<Plane> planes = sweep ? sweep_planes(m) : random_planes(m, 100, 1);
  Contour c;
  for (const Plane& p : planes) slicer.slice(p, c);  // warm up, as a live sweep would be
  run_planes(state, planes, [&](const Plane& p) {
    slicer.slice(p, c);
    benchmark::DoNotOptimize(c.points.data());
    return c.triangles_crossed;
  });
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
  if (slicer.octree_level() >= 0) state.counters["level"] = slicer.octree_level();
}

void slice_cgal(benchmark::State& state, const std::string& name, bool sweep) {
  const Mesh& m = mesh(name);
  const SurfaceMesh sm = to_cgal(m);
  CGAL::Polygon_mesh_slicer<SurfaceMesh, K> slicer(sm);
  const std::vector<Plane> planes = sweep ? sweep_planes(m) : random_planes(m, 100, 1);
  std::vector<std::vector<K::Point_3>> polylines;
  for (const Plane& p : planes) {
    polylines.clear();
    slicer(K::Plane_3(p.normal.x(), p.normal.y(), p.normal.z(), -p.offset),
           std::back_inserter(polylines));
  }
  run_planes(state, planes, [&](const Plane& p) {
    polylines.clear();
    slicer(K::Plane_3(p.normal.x(), p.normal.y(), p.normal.z(), -p.offset),
           std::back_inserter(polylines));
    std::size_t n = 0;
    for (const auto& pl : polylines) n += pl.size() - 1;
    return n;
  });
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}

void build_ours(benchmark::State& state, const std::string& name, SlicerOptions options) {
  const Mesh& m = mesh(name);
  for (auto _ : state) {
    Slicer slicer(m, options);
    benchmark::DoNotOptimize(&slicer);
  }
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}

void build_cgal(benchmark::State& state, const std::string& name) {
  const Mesh& m = mesh(name);
  const SurfaceMesh sm = to_cgal(m);
  for (auto _ : state) {
    CGAL::Polygon_mesh_slicer<SurfaceMesh, K> slicer(sm);
    // The AABB tree is built on the first query: ask one so its build is in the time.
    std::vector<std::vector<K::Point_3>> out;
    slicer(K::Plane_3(0, 0, 1, -sm.point(*sm.vertices().begin()).z()), std::back_inserter(out));
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}

// A display frame (issue 5): slice by the display's plane and draw the contour at the iPad's
// 2732 x 2048, the model scaled to 200 mm, along the sweep above (what a live frame costs).
void frame_ours(benchmark::State& state, const std::string& name) {
  const Mesh& m = mesh(name);
  const std::vector<Plane> planes = sweep_planes(m);
  Vec3d lo = m.positions[0], hi = lo;
  for (const Vec3d& p : m.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double scale = 0.2 / (hi - lo).maxCoeff();
  const Vec3d centre = 0.5 * (lo + hi);
  Mesh scaled = m;
  for (Vec3d& p : scaled.positions) p = (p - centre) * scale;
  std::vector<Pose> poses;
  for (const Plane& p : planes) {
    // The display centred on the model's axis, facing along the plane's normal.
    Pose T = Pose::Identity();
    const Vec3d z = p.normal;
    const Vec3d x = (std::abs(z.x()) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY()).cross(z).normalized();
    T.linear().col(0) = x;
    T.linear().col(1) = z.cross(x);
    T.linear().col(2) = z;
    T.translation() = -(p.normal.dot(centre) - p.offset) * scale * z;
    poses.push_back(T);
  }
  FrameRenderer renderer(scaled, display_model("ipad-pro-12.9"));
  Frame f;
  for (const Pose& T : poses) renderer.render(T, f);  // warm up
  std::vector<double> times;
  std::size_t i = 0, lit = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    renderer.render(poses[i], f);
    benchmark::DoNotOptimize(f.pixels.data());
    times.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    lit += f.pixels.size();
    if (++i == poses.size()) i = 0;
  }
  std::sort(times.begin(), times.end());
  state.counters["median_us"] = times[times.size() / 2];
  state.counters["p95_us"] = times[std::min(times.size() - 1, times.size() * 95 / 100)];
  state.counters["lit_px"] = static_cast<double>(lit) / static_cast<double>(times.size());
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}

void register_all() {
  const std::pair<const char*, SliceMethod> methods[] = {{"traversal", SliceMethod::traversal},
                                                         {"octree", SliceMethod::octree},
                                                         {"bvh", SliceMethod::bvh}};
  for (const char* name : kMeshes) {
    const std::string n = name;
    for (bool sweep : {false, true}) {
      const std::string planes = sweep ? "sweep" : "random";
      for (const auto& [label, method] : methods) {
        benchmark::RegisterBenchmark(("slice/" + planes + "/" + label + "/" + n).c_str(),
                                     [n, m = method, sweep](benchmark::State& s) {
                                       slice_ours(s, n, SlicerOptions{m}, sweep);
                                     })
            ->Unit(benchmark::kMicrosecond)
            ->MinTime(0.3);
      }
      benchmark::RegisterBenchmark(("slice/" + planes + "/cgal/" + n).c_str(),
                                   [n, sweep](benchmark::State& s) { slice_cgal(s, n, sweep); })
          ->Unit(benchmark::kMicrosecond)
          ->MinTime(0.3);
    }
    benchmark::RegisterBenchmark(("frame/sweep/" + n).c_str(),
                                 [n](benchmark::State& s) { frame_ours(s, n); })
        ->Unit(benchmark::kMicrosecond)
        ->MinTime(0.3);
    for (const auto& [label, method] : methods) {
      benchmark::RegisterBenchmark(
          ("build/" + std::string(label) + "/" + n).c_str(),
          [n, m = method](benchmark::State& s) { build_ours(s, n, SlicerOptions{m}); })
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
    }
    benchmark::RegisterBenchmark(("build/cgal/" + n).c_str(),
                                 [n](benchmark::State& s) { build_cgal(s, n); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    // Table 2's level study: the paper's octree at every level, random planes.
    for (int level = 0; level <= 7; ++level) {
      benchmark::RegisterBenchmark(
          ("octree_level/" + std::to_string(level) + "/" + n).c_str(),
          [n, level](benchmark::State& s) {
            slice_ours(s, n, SlicerOptions{SliceMethod::octree, level}, false);
          })
          ->Unit(benchmark::kMicrosecond)
          ->MinTime(0.1);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
