#include "core/random_stream.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace otaform::core {
namespace {

std::vector<std::uint64_t> first_words(RandomStream stream, int count) {
  std::vector<std::uint64_t> words;
  words.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) words.push_back(stream.next_u64());
  return words;
}

TEST(RandomStream, Mix64IsSplitMix64Finaliser) {
  // Reference outputs of Vigna's splitmix64.c seeded with 0: the generator adds the golden gamma
  // to its state and then mixes, so mix64(k * gamma) is its (k+1)-th output.
  constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ULL;
  EXPECT_EQ(mix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(mix64(kGamma), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(mix64(2 * kGamma), 0x06C45D188009454FULL);
}

TEST(RandomStream, SameKeyGivesSameWords) {
  const RandomStream a(123, StreamPurpose::kCoefficient, 4, 1, 2);
  const RandomStream b(123, StreamPurpose::kCoefficient, 4, 1, 2);

  EXPECT_EQ(first_words(a, 100), first_words(b, 100));
}

TEST(RandomStream, NextWordIsCounterIndexedWord) {
  RandomStream stream(5, StreamPurpose::kTopology, 3, 7);
  const RandomStream fixed = stream;

  for (std::uint64_t k = 0; k < 20; ++k) EXPECT_EQ(stream.next_u64(), fixed.at(k));
}

TEST(RandomStream, EveryKeyComponentChangesTheStream) {
  const auto base = first_words(RandomStream(1, StreamPurpose::kCoefficient, 2, 3, 4), 8);

  EXPECT_NE(first_words(RandomStream(2, StreamPurpose::kCoefficient, 2, 3, 4), 8), base);
  EXPECT_NE(first_words(RandomStream(1, StreamPurpose::kTopology, 2, 3, 4), 8), base);
  EXPECT_NE(first_words(RandomStream(1, StreamPurpose::kCoefficient, 3, 3, 4), 8), base);
  EXPECT_NE(first_words(RandomStream(1, StreamPurpose::kCoefficient, 2, 4, 4), 8), base);
  EXPECT_NE(first_words(RandomStream(1, StreamPurpose::kCoefficient, 2, 3, 5), 8), base);
  // xi_ij and xi_ji must be independent draws.
  EXPECT_NE(first_words(RandomStream(1, StreamPurpose::kCoefficient, 2, 4, 3), 8), base);
}

TEST(RandomStream, NeighbouringKeysShareNoWords) {
  // Across 50 x 50 (i, j) keys of one round, no 64-bit first word repeats.
  std::vector<std::uint64_t> words;
  for (std::uint64_t i = 0; i < 50; ++i) {
    for (std::uint64_t j = 0; j < 50; ++j) {
      words.push_back(RandomStream(9, StreamPurpose::kCoefficient, 0, i, j).at(0));
    }
  }
  std::sort(words.begin(), words.end());
  EXPECT_EQ(std::adjacent_find(words.begin(), words.end()), words.end());
}

TEST(RandomStream, UniformHasUnitIntervalMoments) {
  RandomStream stream(2024, StreamPurpose::kTest);
  const int n = 100000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double lo = 1.0;
  double hi = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = stream.uniform();
    sum += u;
    sum_sq += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;

  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  // Standard errors: mean 0.289 / sqrt(n) = 9.1e-4; variance sqrt((1/80 - 1/144) / n) = 2.4e-4.
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12.0, 0.0015);
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
}

TEST(RandomStream, UniformOnIntervalStaysInHalfOpenRange) {
  RandomStream stream(1, StreamPurpose::kTest);
  for (int k = 0; k < 10000; ++k) {
    const double x = stream.uniform(0.4, 1.0);
    EXPECT_GE(x, 0.4);
    EXPECT_LT(x, 1.0);
  }
}

TEST(RandomStream, UniformOpenClosedNeverYieldsLowerEnd) {
  RandomStream stream(3, StreamPurpose::kTest);
  RandomStream mirror(3, StreamPurpose::kTest);
  double lo = 1.0;
  for (int k = 0; k < 100000; ++k) {
    const double xi = stream.uniform_open_closed(0.0, 1.0);
    const double u = mirror.uniform();

    // xi = 1 - u with u in [0, 1): xi in (0, 1].
    ASSERT_EQ(xi, 1.0 - u);
    ASSERT_GT(xi, 0.0);
    ASSERT_LE(xi, 1.0);
    lo = std::min(lo, xi);
  }
  EXPECT_LT(lo, 1e-3);
}

}  // namespace
}  // namespace otaform::core
