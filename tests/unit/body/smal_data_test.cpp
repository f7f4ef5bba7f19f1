// SMAL's data file (body/smal_data.hpp): the committed stand-in read back, and what is refused.
#include "smplsynth/body/smal_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <span>
#include <vector>

#include "support/pickle_bytes.hpp"
#include "support/test_data.hpp"

namespace smplsynth::body {
namespace {

namespace pb = smplsynth::testing::pickle_bytes;
using smplsynth::testing::data_path;
using smplsynth::testing::throws_error_with;

// A float64 array of `rows`×`cols` values 0.5·k, C order, as pickle ops.
std::string float64_array(int rows, int cols, double first = 0.0) {
  std::string data;
  for (int k = 0; k < rows * cols; ++k) {
    const double value = first + 0.5 * k;
    char raw[8];
    std::memcpy(raw, &value, 8);
    data.append(raw, 8);
  }
  return pb::ndarray_ops(pb::binint1(rows) + pb::binint1(cols) + pb::kTuple2, pb::dtype("f8"),
                         false, data);
}

// A protocol-2 pickle of a dict of `entries` (key, value ops), as Python 2 writes it.
std::vector<std::byte> dict_pickle(
    const std::vector<std::pair<std::string, std::string>>& entries) {
  std::string ops = pb::proto(2) + "}" + "(";
  for (const auto& [key, value] : entries)
    ops += pb::short_binstring(key) + value;
  ops += "u.";
  const auto* bytes = reinterpret_cast<const std::byte*>(ops.data());
  return {bytes, bytes + ops.size()};
}

AnimalIdentities parse(const std::vector<std::pair<std::string, std::string>>& entries) {
  return parse_smal_data(dict_pickle(entries), "data.pkl");
}

TEST(SmalData, TheFixtureHoldsFortyOneToysAndFiveFamilyMeans) {
  const AnimalIdentities read = read_smal_data(data_path("smal_data_py2.pkl"));
  EXPECT_EQ(read.toys_betas.rows(), 41);
  EXPECT_EQ(read.toys_betas.cols(), 3);
  EXPECT_EQ(read.cluster_means.rows(), 5);
  EXPECT_EQ(read.cluster_means.cols(), 3);
  EXPECT_GT(read.toys_betas.cwiseAbs().maxCoeff(), 0.1f);  // normal draws, not zeros
}

TEST(SmalData, ReadsTheArraysRowByRow) {
  const AnimalIdentities read =
      parse({{"cluster_cov", float64_array(1, 1)},
             {"toys_betas", float64_array(3, 2, 1.0)},
             {"cluster_means", float64_array(2, 2, -1.0)}});
  ASSERT_EQ(read.toys_betas.rows(), 3);
  EXPECT_EQ(read.toys_betas(0, 0), 1.0f);
  EXPECT_EQ(read.toys_betas(0, 1), 1.5f);
  EXPECT_EQ(read.toys_betas(2, 1), 3.5f);
  EXPECT_EQ(read.cluster_means(1, 0), 0.0f);
  // cluster_means is optional.
  EXPECT_EQ(parse({{"toys_betas", float64_array(2, 4)}}).cluster_means.rows(), 0);
}

TEST(SmalData, RefusesWhatIsNotSmalsDataNamingTheKey) {
  EXPECT_TRUE(throws_error_with([] { parse({{"cluster_means", float64_array(5, 3)}}); },
                                {"data.pkl: toys_betas", "missing", "cluster_means"}));
  EXPECT_TRUE(throws_error_with([] { parse({{"toys_betas", pb::binint1(3)}}); },
                                {"data.pkl: toys_betas", "expected a numpy array", "int"}));
  const std::string flat =
      pb::ndarray_ops(pb::binint1(2) + pb::kTuple1, pb::dtype("f8"), false, std::string(16, '\0'));
  EXPECT_TRUE(throws_error_with([&] { parse({{"toys_betas", flat}}); },
                                {"data.pkl: toys_betas", "expected a 2-d array (N,K)", "(2,)"}));
  EXPECT_TRUE(throws_error_with(
      [] { parse({{"toys_betas", float64_array(41, 3)}, {"cluster_means", float64_array(5, 4)}}); },
      {"data.pkl: cluster_means", "expected (M,3)", "got (5,4)"}));
  std::string nan_data(16, '\0');
  const double nan = std::nan("");
  std::memcpy(nan_data.data() + 8, &nan, 8);
  const std::string with_nan = pb::ndarray_ops(pb::binint1(1) + pb::binint1(2) + pb::kTuple2,
                                               pb::dtype("f8"), false, nan_data);
  EXPECT_TRUE(throws_error_with([&] { parse({{"toys_betas", with_nan}}); },
                                {"toys_betas", "row 0, column 1", "finite"}));
  const double huge = 1e300;  // finite in float64, infinite in float32
  std::memcpy(nan_data.data() + 8, &huge, 8);
  const std::string with_huge = pb::ndarray_ops(pb::binint1(1) + pb::binint1(2) + pb::kTuple2,
                                                pb::dtype("f8"), false, nan_data);
  EXPECT_TRUE(throws_error_with([&] { parse({{"toys_betas", with_huge}}); },
                                {"toys_betas", "row 0, column 1", "finite float32"}));
  const std::string list = pb::proto(2) + "]" + ".";
  EXPECT_TRUE(throws_error_with(
      [&] {
        parse_smal_data(std::as_bytes(std::span(list.data(), list.size())), "data.pkl");
      },
      {"data.pkl", "expected a pickled dict", "list"}));
  // Nothing is ever called: a global outside the policy is refused by name.
  EXPECT_TRUE(throws_error_with(
      [] { parse({{"toys_betas", pb::global("os", "system") + pb::short_binstring("ls") +
                                     pb::kTuple1 + "R"}}); },
      {"os.system", "not allowed"}));
}

}  // namespace
}  // namespace smplsynth::body
