// Several meshes in one picture: shifted along the camera's right axis so that they stand side by
// side without overlapping (a dataset triplet's identity, pose and target, say).
#pragma once

#include <Eigen/Core>
#include <span>

#include "smplsynth/render/passes.hpp"

namespace smplsynth::render {

// Shifts each object along `right` (a unit world direction, e.g. a camera rotation's row 0) so
// that, in the given order, their extents along `right` follow one another separated by
// gap_fraction × the widest extent, the whole row centred where the objects' extents were
// centred on average. Steps: 1. each extent [low_i, high_i] = min/max of vertices · right;
// 2. the row's total width W = Σ widths + gaps; 3. object i starts at (mean centre − W/2) plus
// the widths and gaps before it. Only positions along `right` change (depth is unchanged for an
// orthographic camera looking across `right`). Objects without vertices are left alone.
void place_side_by_side(std::span<SceneObject> objects, const Eigen::Vector3d& right,
                        double gap_fraction = 0.15);

}  // namespace smplsynth::render
