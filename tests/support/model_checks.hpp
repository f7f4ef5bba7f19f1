// Measurements of a body model that its tests check as properties (the default body's and the
// default animal's): shaped rest meshes, body-part labels and their regions, and how much a field
// or a pose changes across each edge.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <span>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::testing {

// v_template + shapedirs · betas: V×3, metres (betas: K).
RowMatrixXf shaped_rest(const body::Model& model, const Eigen::VectorXf& betas);

// Success when every row of `weights` (V×J) has at most `most` nonzeros, all positive, summing
// to 1 within 1e-5; else the first row that does not, and why.
::testing::AssertionResult is_partition_of_unity(const SparseRowMatrixXf& weights, int most);

// Success when every row j of the model's J_regressor is a convex combination (positive weights
// summing to 1 within 1e-5) of vertices within `reach` metres of skeleton[j] that puts the joint,
// computed in double from v_template, within `tolerance` metres of skeleton[j].
::testing::AssertionResult regressor_reproduces(const body::Model& model,
                                                std::span<const Eigen::Vector3d> skeleton,
                                                double tolerance, double reach);

// Each vertex's part: the joint with its largest skinning weight (ties to the lower joint). V.
std::vector<int> largest_weight_parts(const body::Model& model);

// How many connected regions (vertices joined by mesh edges) each joint's part makes: J counts,
// 1 where a part is one piece, 0 where a joint owns no vertex.
std::vector<int> part_region_counts(const body::Model& model);

// The vertices of `rest` (V×3) near the middle of the bone from a to b: within 3 cm of its
// midpoint along it and within `radius` metres of its axis.
std::vector<int> mid_bone_vertices(const RowMatrixXf& rest, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, double radius);

// The most |f_a − f_b| / |rest_a − rest_b| over the edges (a, b) of `faces` (f and rest V×3):
// for f the posed vertices, how far the worst edge stretches; for f a displacement field
// (metres), how steeply it changes across an edge, small for a smooth field.
double worst_edge_ratio(const FaceMatrix& faces, const RowMatrixXf& rest, const RowMatrixXf& f);

}  // namespace smplsynth::testing
