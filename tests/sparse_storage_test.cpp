// The sparse kernels under the setup's normal equations: KᵀK, and storage advised huge pages.

#include "detail/constrained_system.h"
#include "detail/gram_matrix.h"
#include "detail/huge_pages.h"

#include <lapdeform/laplacian.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace lapdeform {
namespace {

using detail::gram_matrix;
using SparseMatrix = Eigen::SparseMatrix<double>;

// The bits of a double: tells −0 from +0, which == does not.
std::uint64_t bits(double x)
{
    std::uint64_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

// Equal as stored: the same shape, column starts, rows and values, bit for bit.
void expect_same_storage(const SparseMatrix& a, const SparseMatrix& b)
{
    ASSERT_EQ(a.rows(), b.rows());
    ASSERT_EQ(a.cols(), b.cols());
    ASSERT_EQ(a.nonZeros(), b.nonZeros());
    ASSERT_TRUE(a.isCompressed());
    ASSERT_TRUE(b.isCompressed());
    for (Eigen::Index j = 0; j <= a.cols(); ++j)
        ASSERT_EQ(a.outerIndexPtr()[j], b.outerIndexPtr()[j]) << "column start " << j;
    for (Eigen::Index e = 0; e < a.nonZeros(); ++e)
    {
        ASSERT_EQ(a.innerIndexPtr()[e], b.innerIndexPtr()[e]) << "entry " << e;
        ASSERT_EQ(bits(a.valuePtr()[e]), bits(b.valuePtr()[e])) << "entry " << e << ": " << a.valuePtr()[e];
    }
}

// A seeded random m × n matrix with about `density` of its entries set, an empty row and an
// empty column among them.
SparseMatrix random_sparse(int m, int n, double density, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(-2.0, 2.0), coin(0.0, 1.0);
    std::vector<Eigen::Triplet<double>> entries;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j)
            if (i != m / 2 && j != n / 3 && coin(rng) < density)
                entries.emplace_back(i, j, value(rng));
    SparseMatrix K(m, n);
    K.setFromTriplets(entries.begin(), entries.end());
    return K;
}

TEST(GramMatrix, AgreesWithEigensProductBitForBit)
{
    for (unsigned seed : {1u, 2u, 3u})
    {
        SCOPED_TRACE(seed);
        const SparseMatrix K = random_sparse(300, 120, 0.04, seed);
        const SparseMatrix expected = K.transpose() * K;
        expect_same_storage(gram_matrix(K), expected);
    }
    // A Laplacian stacked on a wider operator, as the volumetric method's K is.
    const SparseMatrix L = laplacian_matrix(make_icosphere(3)).L;
    SparseMatrix K(2 * L.rows(), L.cols());
    std::vector<Eigen::Triplet<double>> entries;
    for (Eigen::Index j = 0; j < L.cols(); ++j)
        for (SparseMatrix::InnerIterator it(L, j); it; ++it)
        {
            entries.emplace_back(it.row(), j, it.value());
            entries.emplace_back(L.rows() + it.row(), j, 3.0 * it.value() + 1.0);
        }
    K.setFromTriplets(entries.begin(), entries.end());
    const SparseMatrix expected = K.transpose() * K;
    expect_same_storage(gram_matrix(K), expected);

    // Stored zeros of either sign: an entry whose products are all −0 is −0, as Eigen's is.
    SparseMatrix Z(2, 3);
    const std::vector<Eigen::Triplet<double>> zeros{{0, 0, -0.0}, {0, 1, 1.0}, {1, 1, 0.0}, {1, 2, -2.0}};
    Z.setFromTriplets(zeros.begin(), zeros.end());
    const SparseMatrix C = gram_matrix(Z);
    expect_same_storage(C, SparseMatrix(Z.transpose() * Z));
    EXPECT_TRUE(std::signbit(C.coeff(0, 1)));
    EXPECT_TRUE(std::signbit(C.coeff(1, 2)));
}

TEST(GramMatrix, StoresEveryPairOfColumnsThatShareARowAlsoWhereItsSumIsZero)
{
    // K = [1 1 0; 1 −1 0]: KᵀK = [2 0 0; 0 2 0; 0 0 0], its (0, 1) and (1, 0) stored as 0 and
    // its empty third column storing nothing.
    SparseMatrix K(2, 3);
    const std::vector<Eigen::Triplet<double>> entries{
        {0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, -1.0}};
    K.setFromTriplets(entries.begin(), entries.end());
    const SparseMatrix C = gram_matrix(K);
    ASSERT_EQ(C.nonZeros(), 4);
    EXPECT_EQ(C.coeff(0, 0), 2.0);
    EXPECT_EQ(C.coeff(1, 1), 2.0);
    EXPECT_EQ(C.coeff(0, 1), 0.0);
    EXPECT_EQ(C.outerIndexPtr()[3] - C.outerIndexPtr()[2], 0);
    EXPECT_EQ(C.innerIndexPtr()[0], 0);  // rows ascending
    EXPECT_EQ(C.innerIndexPtr()[1], 1);

    const SparseMatrix none = gram_matrix(SparseMatrix(0, 4));
    EXPECT_EQ(none.rows(), 4);
    EXPECT_EQ(none.nonZeros(), 0);
}

TEST(HugePages, AdvisedStorageHoldsWhatIsWrittenAndCopiesBitForBit)
{
    // Above the advised size (32 MiB of values), and below it.
    for (int columns : {1 << 22, 100})
    {
        SCOPED_TRACE(columns);
        SparseMatrix m;
        detail::resize_advised(m, 3, columns, 2 * static_cast<Eigen::Index>(columns));
        for (int j = 0; j <= columns; ++j)
            m.outerIndexPtr()[j] = 2 * j;
        ASSERT_EQ(m.nonZeros(), 2 * static_cast<Eigen::Index>(columns));
        for (int j = 0; j < columns; ++j)
        {
            m.innerIndexPtr()[2 * j] = 0;
            m.innerIndexPtr()[2 * j + 1] = 1 + j % 2;
            m.valuePtr()[2 * j] = 0.5 * j;
            m.valuePtr()[2 * j + 1] = -1.0 / (j + 1);
        }
        EXPECT_EQ(m.coeff(2, 1), -0.5);
        EXPECT_EQ(m.coeff(0, columns - 1), 0.5 * (columns - 1));
        expect_same_storage(detail::advised_copy(m), m);
    }
}

TEST(Blocks, MoveTheirStorageInsteadOfCopyingIt)
{
    SparseMatrix C = laplacian_matrix(make_icosphere(1)).L;
    C = (C.transpose() * C).eval();
    const int n = static_cast<int>(C.rows());
    std::vector<int> unknown_index(n, -1);
    VertexIndices unknowns, held{0, 5};
    for (int i = 0; i < n; ++i)
        if (i != 0 && i != 5)
        {
            unknown_index[i] = static_cast<int>(unknowns.size());
            unknowns.push_back(i);
        }
    detail::Blocks blocks = detail::split_blocks(C, unknown_index, unknowns, held);
    const SparseMatrix unknown = blocks.unknown, coupling = blocks.coupling;
    // The arrays themselves change hands (Eigen 3.4's own move would have copied them).
    const double* unknown_values = blocks.unknown.valuePtr();
    const double* coupling_values = blocks.coupling.valuePtr();
    detail::Blocks moved(std::move(blocks));
    EXPECT_EQ(moved.unknown.valuePtr(), unknown_values);
    EXPECT_EQ(moved.coupling.valuePtr(), coupling_values);
    detail::Blocks assigned;
    assigned = std::move(moved);
    EXPECT_EQ(assigned.unknown.valuePtr(), unknown_values);
    EXPECT_EQ(assigned.coupling.valuePtr(), coupling_values);
    expect_same_storage(assigned.unknown, unknown);
    expect_same_storage(assigned.coupling, coupling);
    EXPECT_EQ(assigned.coupling.cols(), 2);
    EXPECT_EQ(assigned.unknown.coeff(0, 0), C.coeff(1, 1));
}

}  // namespace
}  // namespace lapdeform
