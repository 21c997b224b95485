// A program with its own global operator new, linking every layer of lightpaint (a ROS node, a
// Python binding or a program with jemalloc is in this position). The library must not replace
// the allocator: this program's operator new must be the one every allocation goes through, its
// count exact, and planning still reproducible whatever the heap holds.
//   own_operator_new
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "lightpaint/core/shapes.hpp"
#include "lightpaint/planning/planner.hpp"

namespace {
std::atomic<long> g_news{0};
}

void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

int failures = 0;
void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

lightpaint::Plan plan_tube() {
  std::vector<lightpaint::Vec3d> centre;
  for (int i = 0; i <= 40; ++i)
    centre.emplace_back(100 * std::cos(0.02 * i), 100 * std::sin(0.02 * i), 0.5 * i);
  lightpaint::PlanOptions o;
  o.proxy.max_triangles = 2000;
  o.optimize_evaluations = 20;
  return lightpaint::plan_sweep(lightpaint::shapes::tube(centre, 10, 24), o);
}

}  // namespace

int main() {
  // Exactly the allocations this program makes itself are counted.
  const long before = g_news.load();
  std::vector<int*> ints;
  ints.reserve(1000);
  const long after_reserve = g_news.load();
  for (int i = 0; i < 1000; ++i) ints.push_back(new int(i));
  check(after_reserve - before == 1 && g_news.load() - after_reserve == 1000,
        "1000 news of this program's counted by its own operator new, exactly");
  for (int* p : ints) delete p;

  // The library's allocations, the planner's CGAL skeleton step included, go through it too.
  const long before_plan = g_news.load();
  const lightpaint::Plan a = plan_tube();
  const long plan_news = g_news.load() - before_plan;
  check(plan_news > 1000, "planning allocates through this program's operator new");
  std::printf("      (%ld allocations in one plan)\n", plan_news);

  // Reproducible with another heap history in between.
  std::vector<std::vector<char>> noise;
  for (int i = 0; i < 3000; ++i) noise.emplace_back(16 + (i * 37) % 500);
  for (std::size_t i = 0; i < noise.size(); i += 2) noise[i].clear(), noise[i].shrink_to_fit();
  const lightpaint::Plan b = plan_tube();
  bool same = a.stations.size() == b.stations.size() && !a.stations.empty();
  for (std::size_t i = 0; same && i < a.stations.size(); ++i)
    same = a.stations[i].T_model_display.matrix() == b.stations[i].T_model_display.matrix();
  check(same, "the same plan after a different heap history");
  std::printf("      (%zu stations)\n", a.stations.size());
  return failures == 0 ? 0 : 1;
}
