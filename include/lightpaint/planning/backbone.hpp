#pragma once
// From the skeleton to the backbone of a sweep (the paper's §3.2.1-3.2.3): branches, the longest
// path, pruning by the model's OBB and extension with aligned branches.
#include <cstdint>
#include <vector>

#include "lightpaint/planning/skeleton.hpp"

namespace lightpaint {

enum class PointKind : std::uint8_t { extremity, link, joint };

/// A run of skeleton points between two nodes (joints or extremities) with only link points
/// between them.
struct Branch {
  std::vector<std::uint32_t> points;  ///< skeleton point indices, from node `a` to node `b`
  std::uint32_t a = 0, b = 0;         ///< its end points (skeleton point indices)
  double length = 0;                  ///< its weight: the sum of its edge lengths
};

struct BranchGraph {
  std::vector<PointKind> kinds;  ///< per skeleton point
  std::vector<Branch> branches;
  /// Branches left out to make the graph a tree: the lightest branch of each cycle (a maximum
  /// spanning tree keeps the heaviest). Cycles without any joint (a ring) are split in two
  /// halves at two opposite points first.
  std::vector<std::uint32_t> cycle_breaks;
  std::vector<bool> in_tree;  ///< per branch
};

/// Classifies points (1 neighbour: extremity, 2: link, more: joint) and groups them into
/// branches; breaks cycles with a maximum spanning tree.
BranchGraph make_branch_graph(const Skeleton& skeleton);

/// A path through the branch tree: branches in order, each maybe reversed.
struct BranchPath {
  struct Step {
    std::uint32_t branch;
    bool reversed;  ///< traversed from b to a
  };
  std::vector<Step> steps;
  double length = 0;
  std::uint32_t first_node(const BranchGraph& graph) const;
  std::uint32_t last_node(const BranchGraph& graph) const;
};

/// The heaviest path of the tree (weights = branch lengths), by two searches (§3.2.2): the
/// farthest node from any node, then the farthest from that one. Over all components of the tree.
BranchPath longest_path(const BranchGraph& graph, const Skeleton& skeleton);

/// The skeleton points of a path in order (each node once).
std::vector<Vec3d> path_points(const BranchPath& path, const BranchGraph& graph,
                               const Skeleton& skeleton);

struct BackboneOptions {
  /// End branches more than this many degrees off the model's major axis are pruned (§3.2.3).
  double prune_angle_deg = 45.0;
  /// Unused branches at the path's ends within this many degrees of the axis extend it.
  double extend_angle_deg = 30.0;
};

struct Backbone {
  BranchPath longest;                 ///< before pruning (Figure 3 b)
  std::vector<std::uint32_t> pruned;  ///< branches removed from its ends (Figure 3 d, green)
  std::vector<std::uint32_t> added;   ///< branches added at its ends (Figure 4 e)
  BranchPath path;                    ///< the backbone (Figure 3 e)
  std::vector<Vec3d> points;          ///< its skeleton points in order
};

/// Longest path, pruned and extended against `major_axis` (unit).
Backbone extract_backbone(const BranchGraph& graph, const Skeleton& skeleton,
                          const Vec3d& major_axis, const BackboneOptions& options = {});

}  // namespace lightpaint
