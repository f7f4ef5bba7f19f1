#include "smplsynth/body/vertex_parts.hpp"

#include <gtest/gtest.h>

namespace smplsynth::body {
namespace {

TEST(VertexParts, AreTheArgmaxOfTheWeights) {
  SparseRowMatrixXf weights(3, 24);
  weights.insert(0, 5) = 0.7f;
  weights.insert(0, 9) = 0.3f;
  weights.insert(1, 2) = 0.5f;
  weights.insert(1, 23) = 0.5f;  // a tie: the lower joint
  weights.makeCompressed();      // vertex 2 has no weights: joint 0
  EXPECT_EQ(vertex_parts(weights), (std::vector<std::int32_t>{5, 2, 0}));
}

}  // namespace
}  // namespace smplsynth::body
