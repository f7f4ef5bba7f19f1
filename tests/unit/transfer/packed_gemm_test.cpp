// Tests for src/transfer/packed_gemm.hpp against a plain double-precision product, on sizes that
// exercise every edge: rows not a multiple of the tile, depth over one block, vertices over one
// block with a ragged end, and strides wider than the rows.
#include "transfer/packed_gemm.hpp"

#include <gtest/gtest.h>

#include "smplsynth/core/matrix.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/threading.hpp"

namespace smplsynth::transfer::detail {
namespace {

RowMatrixXf random_matrix(int rows, int cols, std::uint64_t seed) {
  RandomStream random(seed, "gemm-test", 0);
  RowMatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m.data()[i] = static_cast<float>(random.uniform(-1, 1));
  return m;
}

struct Case {
  int M, K, N;
  std::ptrdiff_t ldx_pad, ldy_pad;
};

class PackedGemm : public ::testing::TestWithParam<Case> {};
INSTANTIATE_TEST_SUITE_P(Sizes, PackedGemm,
                         ::testing::Values(Case{8, 48, 48, 0, 0}, Case{13, 300, 100, 5, 16},
                                           Case{3, 1, 7, 0, 0}, Case{70, 513, 437, 16, 3},
                                           Case{1, 600, 1, 1, 1}));

TEST_P(PackedGemm, MatchesDoublePrecisionProduct) {
  const auto [M, K, N, ldx_pad, ldy_pad] = GetParam();
  const RowMatrixXf W = random_matrix(M, K, 1);
  const Eigen::VectorXf b = random_matrix(M, 1, 2);
  const std::ptrdiff_t ldx = N + ldx_pad, ldy = N + ldy_pad;
  const RowMatrixXf X = random_matrix(K, static_cast<int>(ldx), 3);
  RowMatrixXf Y = RowMatrixXf::Constant(M, ldy, 42.0f);  // padding must stay untouched

  const PackedMatrix packed(W, b);
  GemmScratch scratch;
  packed.multiply(X.data(), ldx, N, Y.data(), ldy, scratch);

  const Eigen::MatrixXd expected =
      (W.cast<double>() * X.leftCols(N).cast<double>()).colwise() + b.cast<double>();
  const double error = (Y.leftCols(N).cast<double>() - expected).cwiseAbs().maxCoeff();
  EXPECT_LT(error, 1e-5 * std::sqrt(K));
  if (ldy_pad > 0) {
    EXPECT_TRUE((Y.rightCols(ldy_pad).array() == 42.0f).all());
  }
}

TEST(PackedGemmThreads, ResultDoesNotDependOnTheThreadCount) {
  const RowMatrixXf W = random_matrix(20, 70, 4), X = random_matrix(70, 1000, 5);
  const PackedMatrix packed(W, Eigen::VectorXf());
  GemmScratch scratch;
  RowMatrixXf one(20, 1000), two(20, 1000);
  const int before = thread_count();
  set_thread_count(1);
  packed.multiply(X.data(), 1000, 1000, one.data(), 1000, scratch);
  set_thread_count(2);
  packed.multiply(X.data(), 1000, 1000, two.data(), 1000, scratch);
  set_thread_count(before);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace smplsynth::transfer::detail
