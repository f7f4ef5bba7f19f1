// The MT19937 streams against numpy and Python's `random` (tests/data/npt_streams.npz, written
// by tools/fixtures/make_stream_fixtures.py from the interpreters themselves).
#include "smplsynth/core/mersenne_twister.hpp"

#include <gtest/gtest.h>

#include "smplsynth/io/npz.hpp"
#include "support/test_data.hpp"

namespace smplsynth {
namespace {

const io::NpzArrays& streams() {
  static const io::NpzArrays arrays = io::read_npz(testing::data_path("npt_streams.npz"));
  return arrays;
}

template <class T>
std::vector<T> fixture(const std::string& key) {
  return io::to_c_order<T>(streams().at(key), key);
}

TEST(MersenneTwister, NumpyLegacySeedingGivesNumpysOutputsAndDoubles) {
  const auto seeds = fixture<std::int64_t>("numpy_seeds");
  const auto raw = fixture<std::int64_t>("numpy_raw");
  const auto doubles = fixture<double>("numpy_rand");
  const std::size_t R = raw.size() / seeds.size(), D = doubles.size() / seeds.size();
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    Mt19937 outputs = Mt19937::seeded_with(static_cast<std::uint32_t>(seeds[s]));
    for (std::size_t n = 0; n < R; ++n)
      ASSERT_EQ(outputs.next_u32(), raw[s * R + n]) << "seed " << seeds[s] << ", output " << n;
    Mt19937 uniform = Mt19937::seeded_with(static_cast<std::uint32_t>(seeds[s]));
    for (std::size_t n = 0; n < D; ++n)
      ASSERT_EQ(uniform.next_double(), doubles[s * D + n]) << "seed " << seeds[s];
  }
}

TEST(MersenneTwister, PythonSeedingGivesPythonsOutputsAndDoubles) {
  const auto seeds = fixture<std::int64_t>("python_seeds");
  const auto raw = fixture<std::int64_t>("python_raw");
  const auto doubles = fixture<double>("python_random");
  const std::size_t R = raw.size() / seeds.size(), D = doubles.size() / seeds.size();
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    Mt19937 outputs = python_seeded(static_cast<std::uint64_t>(seeds[s]));
    for (std::size_t n = 0; n < R; ++n)
      ASSERT_EQ(outputs.next_u32(), raw[s * R + n]) << "seed " << seeds[s] << ", output " << n;
    Mt19937 uniform = python_seeded(static_cast<std::uint64_t>(seeds[s]));
    for (std::size_t n = 0; n < D; ++n)
      ASSERT_EQ(uniform.next_double(), doubles[s * D + n]) << "seed " << seeds[s];
  }
}

TEST(MersenneTwister, UniformInDegreesThenRadiansIsPythons) {
  const auto rows = fixture<double>("python_uniform");  // (lo, hi, radians(uniform(lo, hi)))
  Mt19937 random = python_seeded(7);
  for (std::size_t r = 0; r < rows.size(); r += 3)
    EXPECT_EQ(python_radians(python_uniform(random, rows[r], rows[r + 1])), rows[r + 2])
        << "uniform(" << rows[r] << ", " << rows[r + 1] << ")";
}

TEST(MersenneTwister, TheReferenceOutputOfTheAlgorithmsAuthors) {
  // mt19937ar.c's published check: init_by_array({0x123, 0x234, 0x345, 0x456}), output 1.
  const std::uint32_t key[] = {0x123, 0x234, 0x345, 0x456};
  EXPECT_EQ(Mt19937::seeded_with_key(key).next_u32(), 1067595299U);
  // And std::mt19937 (init_genrand) agrees for seed 5489, the 10000th output being 4123659995.
  Mt19937 mt = Mt19937::seeded_with(5489);
  for (int n = 1; n < 10000; ++n)
    mt.next_u32();
  EXPECT_EQ(mt.next_u32(), 4123659995U);
}

}  // namespace
}  // namespace smplsynth
