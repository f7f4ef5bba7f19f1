// The steps every procedural body model goes through (docs/default-body.md, "How it is made"):
// the blueprint's skin as a mesh of an exact vertex count, then the model arrays rigged on it.
// The default body and the default animal differ only in their blueprints and sizes.
#pragma once

#include <span>
#include <string>

#include "body_plan.hpp"
#include "isosurface.hpp"
#include "smplsynth/body/model.hpp"

namespace smplsynth::body::synth {

// How finely a skin is made.
struct SkinResolution {
  int vertices;      // V of the result: a closed genus-0 mesh then has 2V − 4 faces
  double grid_step;  // metres: the isosurface grid, fine enough for the thinnest part
  int relax_steps;   // rounds of tangential smoothing after the decimation
};

// The zero set of body_distance(plan, ·), extracted on a grid around every primitive and brought
// to exactly resolution.vertices vertices on the same surface (remesh_to_vertex_count).
TriangleMesh synthesize_skin(const BodyPlan& plan, const SkinResolution& resolution);

// The arrays of a model whose rest shape is `rest` and whose skin is `skin`: v_template and f
// from the skin, shapedirs from `moved` (shape_directions: one column per moved plan), zero
// posedirs (3V×9(J−1): the forward pass skips them), the joint regressor and skinning weights of
// rig.hpp, and the kinematic tree `parents` / `names` (J each, the plan's joint order).
ModelArrays rigged_arrays(const BodyPlan& rest, std::span<const BodyPlan> moved,
                          const TriangleMesh& skin, std::span<const int> parents,
                          std::span<const std::string> names);

}  // namespace smplsynth::body::synth
