#pragma once
// A picture of a plan, like the paper's Figures 3 and 4 (a-f): the model, its skeleton, the
// pruned and added branches, the backbone, the fitted and extended path and a few display
// rectangles, seen along the model's thinnest OBB axis.
#include "lightpaint/core/image.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/planning/planner.hpp"

namespace lightpaint {

Image render_plan(const Plan& plan, const Mesh& scaled_model, int width, int height);

}  // namespace lightpaint
