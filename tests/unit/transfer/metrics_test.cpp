// Tests for smplsynth/transfer/metrics.hpp: PMD on meshes whose value is known by hand.
#include "smplsynth/transfer/metrics.hpp"

#include <gtest/gtest.h>

#include "smplsynth/core/error.hpp"
#include "support/test_data.hpp"

namespace smplsynth::transfer {
namespace {

using smplsynth::testing::throws_error_with;

RowMatrixXf rows(std::initializer_list<std::initializer_list<float>> values) {
  RowMatrixXf m(static_cast<Eigen::Index>(values.size()), 3);
  Eigen::Index r = 0;
  for (const auto& row : values) {
    Eigen::Index c = 0;
    for (const float v : row)
      m(r, c++) = v;
    ++r;
  }
  return m;
}

TEST(Pmd, ByHandOnTwoVertices) {
  // Centred: prediction ±0.5, target ±1 in every coordinate → every difference is 0.5.
  const RowMatrixXf prediction = rows({{0, 0, 0}, {1, 1, 1}});
  const RowMatrixXf target = rows({{0, 0, 0}, {2, 2, 2}});
  EXPECT_DOUBLE_EQ(pmd(prediction, target), 0.25);
}

TEST(Pmd, IgnoresWhereEachMeshIs) {
  // Both meshes are centred on their own bounding boxes first: a translation costs nothing.
  const RowMatrixXf a = rows({{0.1f, 0.2f, 0.3f}, {-0.4f, 1.5f, 0.25f}, {0.5f, -0.75f, 0.0f}});
  const RowMatrixXf moved = a.rowwise() + Eigen::RowVector3f(3.0f, -2.0f, 0.5f);
  EXPECT_NEAR(pmd(a, moved), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(pmd(a, a), 0.0);
}

TEST(Pmd, OneDisplacedVertexInsideTheBox) {
  // Moving an interior vertex by d along x leaves both boxes as they were: PMD = d² / (3V).
  const RowMatrixXf target = rows({{-1, -1, -1}, {1, 1, 1}, {0, 0, 0}, {0.5f, 0.5f, 0.5f}});
  RowMatrixXf prediction = target;
  prediction(2, 0) = 0.25f;
  EXPECT_DOUBLE_EQ(pmd(prediction, target), 0.0625 / 12.0);
}

TEST(Pmd, RefusesMismatchedMeshes) {
  EXPECT_TRUE(throws_error_with([] { pmd(RowMatrixXf(3, 3), RowMatrixXf(4, 3)); },
                                {"pmd", "same V", "3×3 and 4×3"}));
  EXPECT_TRUE(throws_error_with([] { pmd(RowMatrixXf(0, 3), RowMatrixXf(0, 3)); }, {"V ≥ 1"}));
}

}  // namespace
}  // namespace smplsynth::transfer
