#include "lightpaint/planning/backbone.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/obb.hpp"
#include "lightpaint/core/union_find.hpp"

namespace lightpaint {
namespace {

constexpr double kPi = 3.14159265358979323846;

double polyline_length(const std::vector<std::uint32_t>& ids, const Skeleton& s) {
  double len = 0;
  for (std::size_t i = 1; i < ids.size(); ++i)
    len += (s.points[ids[i]] - s.points[ids[i - 1]]).norm();
  return len;
}

// Splits a closed run of points (first == last) at its point halfway by length.
void split_loop(std::vector<std::uint32_t> loop, const Skeleton& s, std::vector<Branch>& out) {
  const double total = polyline_length(loop, s);
  double acc = 0;
  std::size_t mid = loop.size() / 2;
  for (std::size_t i = 1; i < loop.size(); ++i) {
    acc += (s.points[loop[i]] - s.points[loop[i - 1]]).norm();
    if (acc >= 0.5 * total * (1 - 1e-12)) {
      mid = i;
      break;
    }
  }
  mid = std::clamp<std::size_t>(mid, 1, loop.size() - 2);
  Branch first, second;
  first.points.assign(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(mid) + 1);
  second.points.assign(loop.begin() + static_cast<std::ptrdiff_t>(mid), loop.end());
  for (Branch* b : {&first, &second}) {
    b->a = b->points.front();
    b->b = b->points.back();
    b->length = polyline_length(b->points, s);
    out.push_back(std::move(*b));
  }
}

}  // namespace

BranchGraph make_branch_graph(const Skeleton& skeleton) {
  const std::size_t n = skeleton.points.size();
  if (n < 2 || skeleton.edges.empty()) {
    throw InputError("the model's skeleton has " + std::to_string(n) +
                     " points and no branch: the model is too small or too round for a path; "
                     "try a larger model or a straight sweep");
  }
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (auto [a, b] : skeleton.edges) {
    if (a == b || a >= n || b >= n) continue;
    if (std::find(adj[a].begin(), adj[a].end(), b) != adj[a].end()) continue;
    adj[a].push_back(b);
    adj[b].push_back(a);
  }
  BranchGraph g;
  g.kinds.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    g.kinds[i] = adj[i].size() == 1   ? PointKind::extremity
                 : adj[i].size() == 2 ? PointKind::link
                                      : PointKind::joint;
  }
  auto is_node = [&](std::uint32_t v) { return adj[v].size() != 2; };
  // Walk every edge once: from each node along each of its edges to the next node.
  std::vector<std::vector<bool>> used(n);
  for (std::size_t i = 0; i < n; ++i) used[i].assign(adj[i].size(), false);
  auto mark = [&](std::uint32_t a, std::uint32_t b) {
    for (std::size_t k = 0; k < adj[a].size(); ++k) {
      if (adj[a][k] == b) used[a][k] = true;
    }
    for (std::size_t k = 0; k < adj[b].size(); ++k) {
      if (adj[b][k] == a) used[b][k] = true;
    }
  };
  std::vector<Branch> raw;
  auto walk = [&](std::uint32_t start, std::uint32_t next) {
    std::vector<std::uint32_t> run{start};
    std::uint32_t prev = start, cur = next;
    mark(prev, cur);
    run.push_back(cur);
    while (!is_node(cur) && cur != start) {
      const std::uint32_t nxt = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
      prev = cur;
      cur = nxt;
      mark(prev, cur);
      run.push_back(cur);
    }
    return run;
  };
  for (std::uint32_t v = 0; v < n; ++v) {
    if (!is_node(v)) continue;
    for (std::size_t k = 0; k < adj[v].size(); ++k) {
      if (used[v][k]) continue;
      std::vector<std::uint32_t> run = walk(v, adj[v][k]);
      if (run.front() == run.back()) {
        split_loop(std::move(run), skeleton, raw);  // a loop through one joint
      } else {
        Branch b;
        b.a = run.front();
        b.b = run.back();
        b.length = polyline_length(run, skeleton);
        b.points = std::move(run);
        raw.push_back(std::move(b));
      }
    }
  }
  // What is left are rings of link points only: split each in two halves.
  for (std::uint32_t v = 0; v < n; ++v) {
    for (std::size_t k = 0; k < adj[v].size(); ++k) {
      if (used[v][k]) continue;
      split_loop(walk(v, adj[v][k]), skeleton, raw);
    }
  }
  // Maximum spanning tree over the branches (Kruskal, heaviest first).
  std::vector<std::uint32_t> order(raw.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t x, std::uint32_t y) { return raw[x].length > raw[y].length; });
  UnionFind uf(n);
  g.in_tree.assign(raw.size(), false);
  for (std::uint32_t i : order) {
    if (uf.unite(raw[i].a, raw[i].b)) {
      g.in_tree[i] = true;
    } else {
      g.cycle_breaks.push_back(i);
    }
  }
  g.branches = std::move(raw);
  return g;
}

std::uint32_t BranchPath::first_node(const BranchGraph& graph) const {
  const Branch& b = graph.branches[steps.front().branch];
  return steps.front().reversed ? b.b : b.a;
}
std::uint32_t BranchPath::last_node(const BranchGraph& graph) const {
  const Branch& b = graph.branches[steps.back().branch];
  return steps.back().reversed ? b.a : b.b;
}

BranchPath longest_path(const BranchGraph& graph, const Skeleton& skeleton) {
  const std::size_t n = skeleton.points.size();
  std::vector<std::vector<std::uint32_t>> incident(n);
  for (std::uint32_t i = 0; i < graph.branches.size(); ++i) {
    if (!graph.in_tree[i]) continue;
    incident[graph.branches[i].a].push_back(i);
    incident[graph.branches[i].b].push_back(i);
  }
  std::vector<double> dist(n);
  std::vector<std::int64_t> via(n);  // branch that reached the node
  // Breadth-first over the tree, accumulating branch weights; returns the farthest node.
  auto farthest = [&](std::uint32_t from) {
    std::fill(dist.begin(), dist.end(), -1.0);
    std::fill(via.begin(), via.end(), -1);
    std::vector<std::uint32_t> queue{from};
    dist[from] = 0;
    std::uint32_t best = from;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t v = queue[q];
      if (dist[v] > dist[best]) best = v;
      for (std::uint32_t bi : incident[v]) {
        const Branch& b = graph.branches[bi];
        const std::uint32_t w = b.a == v ? b.b : b.a;
        if (dist[w] >= 0) continue;
        dist[w] = dist[v] + b.length;
        via[w] = bi;
        queue.push_back(w);
      }
    }
    return best;
  };
  BranchPath best;
  std::vector<bool> seen(n, false);
  for (std::uint32_t start = 0; start < n; ++start) {
    if (seen[start] || incident[start].empty()) continue;
    const std::uint32_t u = farthest(start);
    for (std::uint32_t v = 0; v < n; ++v) {
      if (dist[v] >= 0) seen[v] = true;
    }
    const std::uint32_t w = farthest(u);
    if (dist[w] <= best.length && !best.steps.empty()) continue;
    BranchPath path;
    path.length = dist[w];
    for (std::uint32_t v = w; v != u;) {
      const std::uint32_t bi = static_cast<std::uint32_t>(via[v]);
      const Branch& b = graph.branches[bi];
      // Walking back from w: the branch is traversed (in the path's order, u to w) towards v.
      path.steps.push_back({bi, b.a == v});
      v = b.a == v ? b.b : b.a;
    }
    std::reverse(path.steps.begin(), path.steps.end());
    best = std::move(path);
  }
  if (best.steps.empty()) throw InputError("the model's skeleton has no branch to follow");
  return best;
}

std::vector<Vec3d> path_points(const BranchPath& path, const BranchGraph& graph,
                               const Skeleton& skeleton) {
  std::vector<Vec3d> out;
  for (const BranchPath::Step& st : path.steps) {
    const auto& ids = graph.branches[st.branch].points;
    const std::size_t m = ids.size();
    for (std::size_t k = out.empty() ? 0 : 1; k < m; ++k) {
      out.push_back(skeleton.points[ids[st.reversed ? m - 1 - k : k]]);
    }
  }
  return out;
}

namespace {

// |cos| of the angle between a branch's principal direction and the axis.
double alignment(const Branch& b, const Skeleton& s, const Vec3d& axis) {
  std::vector<Vec3d> pts;
  pts.reserve(b.points.size());
  for (std::uint32_t i : b.points) pts.push_back(s.points[i]);
  return std::abs(principal_direction(pts).dot(axis));
}

}  // namespace

Backbone extract_backbone(const BranchGraph& graph, const Skeleton& skeleton,
                          const Vec3d& major_axis, const BackboneOptions& options) {
  Backbone out;
  out.longest = longest_path(graph, skeleton);
  out.path = out.longest;
  const double cos_prune = std::cos(options.prune_angle_deg * kPi / 180.0);
  const double cos_extend = std::cos(options.extend_angle_deg * kPi / 180.0);
  std::vector<bool> on_path(graph.branches.size(), false);
  for (const auto& st : out.path.steps) on_path[st.branch] = true;
  // Prune: end branches that disagree with the major axis, from both ends inward.
  auto& steps = out.path.steps;
  while (steps.size() > 1) {
    const double front = alignment(graph.branches[steps.front().branch], skeleton, major_axis);
    const double back = alignment(graph.branches[steps.back().branch], skeleton, major_axis);
    if (front >= cos_prune && back >= cos_prune) break;
    const bool cut_front = front < back;  // the worse end first
    const auto st = cut_front ? steps.front() : steps.back();
    out.pruned.push_back(st.branch);
    out.path.length -= graph.branches[st.branch].length;
    if (cut_front) {
      steps.erase(steps.begin());
    } else {
      steps.pop_back();
    }
  }
  std::vector<bool> excluded = on_path;  // the longest path's branches, pruned or kept
  // Extend: at each end, the best-aligned unused tree branch that lengthens the path's span
  // along the major axis (it must not double back), repeatedly.
  for (int end = 0; end < 2; ++end) {
    for (;;) {
      const std::uint32_t node = end == 0 ? out.path.first_node(graph) : out.path.last_node(graph);
      const double other = major_axis.dot(
          skeleton.points[end == 0 ? out.path.last_node(graph) : out.path.first_node(graph)]);
      const double reach = std::abs(major_axis.dot(skeleton.points[node]) - other);
      double best_score = cos_extend;
      std::int64_t best = -1;
      for (std::uint32_t i = 0; i < graph.branches.size(); ++i) {
        const Branch& b = graph.branches[i];
        if (excluded[i] || !graph.in_tree[i] || (b.a != node && b.b != node)) continue;
        const std::uint32_t far = b.a == node ? b.b : b.a;
        if (std::abs(major_axis.dot(skeleton.points[far]) - other) <= reach) continue;
        const double score = alignment(b, skeleton, major_axis);
        if (score >= best_score) {
          best_score = score;
          best = i;
        }
      }
      if (best < 0) break;
      const std::uint32_t bi = static_cast<std::uint32_t>(best);
      const Branch& b = graph.branches[bi];
      excluded[bi] = true;
      out.added.push_back(bi);
      out.path.length += b.length;
      if (end == 0) {
        steps.insert(steps.begin(), {bi, b.a == node});  // ends at node
      } else {
        steps.push_back({bi, b.b == node});  // starts at node
      }
    }
  }
  out.points = path_points(out.path, graph, skeleton);
  return out;
}

}  // namespace lightpaint
