/// idl/sparse_weights.h: a realised H_k travels as its nonzero entries and comes back bit for
/// bit.

#include "idl/sparse_weights.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

namespace idl = otaform::idl;
using otaform::core::Matrix;

namespace {

/// Equal as bits, entry by entry (operator== would take -0.0 for 0.0).
bool same_bits(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(SparseWeights, AnAsymmetricMatrixRoundTripsBitForBit) {
  Matrix h = Matrix::Zero(5, 5);
  h(0, 0) = 1.0 / 3.0;
  h(0, 4) = 2.0 / 3.0;
  h(3, 1) = std::numeric_limits<double>::denorm_min();
  h(3, 3) = 1.0 - std::numeric_limits<double>::epsilon();
  h(4, 2) = 0.1;
  const idl::SparseWeights s = idl::sparse_weights(h);
  EXPECT_EQ(s.side, 5U);
  EXPECT_EQ(s.index, (std::vector<std::uint32_t>{0, 4, 16, 18, 22}));  // i * 5 + j, row-major
  EXPECT_EQ(s.value.size(), 5U);
  EXPECT_TRUE(same_bits(idl::dense_weights(s), h));
}

TEST(SparseWeights, OnlyNonzeroEntriesAreKept) {
  Matrix h = Matrix::Identity(100, 100);
  h(7, 8) = std::numeric_limits<double>::quiet_NaN();  // kept: validation rejects it
  const idl::SparseWeights s = idl::sparse_weights(h);
  EXPECT_EQ(s.index.size(), 101U);
  EXPECT_EQ(s.value.size(), 101U);
  EXPECT_EQ(s.index[8], 7U * 100U + 8U);
}

TEST(SparseWeights, NoMatrixIsSideZeroWithoutEntries) {
  const idl::SparseWeights s = idl::sparse_weights(Matrix());
  EXPECT_EQ(s.side, 0U);
  EXPECT_TRUE(s.index.empty());
  EXPECT_TRUE(s.value.empty());
  EXPECT_EQ(idl::dense_weights(s).size(), 0);
}

TEST(SparseWeights, DenseIgnoresEntriesOutsideTheMatrixOrWithoutAValue) {
  idl::SparseWeights s{3, {0, 9, 4, 8}, {0.5, 0.25, 0.75}};  // 9 >= 3 * 3; 8 has no value
  Matrix want = Matrix::Zero(3, 3);
  want(0, 0) = 0.5;
  want(1, 1) = 0.75;
  EXPECT_TRUE(same_bits(idl::dense_weights(s), want));
}

}  // namespace
