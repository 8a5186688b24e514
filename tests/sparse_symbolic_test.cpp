// The solver module's symbolic kernels (lib/src/detail/sparse_symbolic.h): the symmetric
// permutation the LU factors, and the elimination tree and column counts its analysis starts
// from.
#include "detail/sparse_symbolic.h"

#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>
#include <lapdeform/shapes.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace lapdeform::detail {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// A matrix of symmetric pattern from its lower-triangle entries (i ≥ j), both triangles stored,
// with distinct values (an upper entry's differs from its transpose's), so that a permuted entry
// shows where it came from.
SparseMatrix symmetric(int n, const std::vector<std::pair<int, int>>& lower)
{
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i)
        t.emplace_back(i, i, 1000.0 + i);
    for (const auto& [i, j] : lower)
        if (i != j)
        {
            const double v = 1.0 + i + 0.001 * j;
            t.emplace_back(i, j, v);
            t.emplace_back(j, i, v + 0.5);
        }
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    return A;
}

// A random symmetric pattern: each lower entry present with probability `density` (seeded).
SparseMatrix random_symmetric(int n, double density, unsigned seed)
{
    std::mt19937 rng(seed);
    std::bernoulli_distribution present(density);
    std::vector<std::pair<int, int>> lower;
    for (int j = 0; j < n; ++j)
        for (int i = j + 1; i < n; ++i)
            if (present(rng))
                lower.emplace_back(i, j);
    return symmetric(n, lower);
}

// The non-zeros of the Cholesky factor by elimination itself: the symbolic pattern of L from a
// factorisation of a matrix with A's pattern made safely positive definite (diagonally
// dominant), in A's order. No value cancels in such a factor.
double factor_nonzeros(const SparseMatrix& A)
{
    SparseMatrix M = A;
    for (int j = 0; j < M.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(M, j); it; ++it)
            it.valueRef() = it.row() == it.col() ? 10.0 * M.rows() : 1.0;
    Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success);
    const SparseMatrix L = llt.matrixL();
    return static_cast<double>(L.nonZeros());
}

// The Cholesky factor's non-zeros from the kernels: the sum of the column counts.
double cholesky_nonzeros(const SparseMatrix& A)
{
    const std::vector<int> parent = elimination_tree(A);
    const std::vector<int> count = column_counts(A, parent, postorder(parent));
    return std::accumulate(count.begin(), count.end(), 0.0);
}

Permutation random_permutation(int n, unsigned seed)
{
    Permutation P(n);
    P.setIdentity();
    std::mt19937 rng(seed);
    std::shuffle(P.indices().data(), P.indices().data() + n, rng);
    return P;
}

TEST(CholeskyNonzeros, KnownFill)
{
    const int n = 9;
    std::vector<std::pair<int, int>> path, arrow_last, arrow_first;
    for (int i = 1; i < n; ++i)
    {
        path.emplace_back(i, i - 1);
        arrow_last.emplace_back(n - 1, i - 1);  // every column meets the last: no fill
        arrow_first.emplace_back(i, 0);         // the first column meets every one: full fill
    }
    EXPECT_EQ(cholesky_nonzeros(symmetric(n, path)), 2 * n - 1);
    EXPECT_EQ(cholesky_nonzeros(symmetric(n, arrow_last)), 2 * n - 1);
    EXPECT_EQ(cholesky_nonzeros(symmetric(n, arrow_first)), n * (n + 1) / 2);
    EXPECT_EQ(cholesky_nonzeros(symmetric(n, {})), n);  // diagonal: n trees of one node
    EXPECT_EQ(cholesky_nonzeros(SparseMatrix(0, 0)), 0);
}

TEST(CholeskyNonzeros, AForestCountsEachTree)
{
    // Blocks with no entry between them, their nodes interleaved: a path of 4 (7 entries in L),
    // an arrow of 5 whose first column meets every other (15, full) and three lone nodes, 2, 5
    // and 8 (1 each).
    const std::vector<int> path{0, 3, 6, 9}, arrow{1, 4, 7, 10, 11};
    std::vector<std::pair<int, int>> lower;
    for (std::size_t k = 1; k < path.size(); ++k)
        lower.emplace_back(path[k], path[k - 1]);
    for (std::size_t k = 1; k < arrow.size(); ++k)
        lower.emplace_back(arrow[k], arrow[0]);
    const SparseMatrix A = symmetric(12, lower);
    EXPECT_EQ(cholesky_nonzeros(A), 7 + 15 + 3);
    EXPECT_EQ(cholesky_nonzeros(A), factor_nonzeros(A));
}

TEST(CholeskyNonzeros, EqualsTheFactorsOfRandomPatterns)
{
    for (unsigned seed = 1; seed <= 20; ++seed)
    {
        const SparseMatrix A = random_symmetric(40, seed % 2 ? 0.05 : 0.15, seed);
        EXPECT_EQ(cholesky_nonzeros(A), factor_nonzeros(A)) << "seed " << seed;
    }
}

TEST(CholeskyNonzeros, EqualsTheFactorOfAnOrderedMeshSystem)
{
    // LᵀL of an icosphere (642 vertices), the two-ring pattern the deformation factors, under AMD.
    const SparseMatrix L = laplacian_matrix(make_icosphere(3)).L;
    SparseMatrix A = L.transpose() * L;
    A.makeCompressed();
    Permutation P;
    Eigen::AMDOrdering<int>()(A.selfadjointView<Eigen::Lower>(), P);
    SparseMatrix PA;
    PA = A.twistedBy(P.inverse());
    EXPECT_EQ(cholesky_nonzeros(PA), factor_nonzeros(PA));
    EXPECT_EQ(cholesky_nonzeros(A), factor_nonzeros(A));  // the mesh's own order
    EXPECT_GT(cholesky_nonzeros(A), 2.0 * cholesky_nonzeros(PA));  // fills in far more than AMD's
}

TEST(PermuteSymmetricPattern, GathersEigensSymmetricPermutation)
{
    for (unsigned seed = 1; seed <= 10; ++seed)
    {
        const SparseMatrix A = random_symmetric(30, 0.2, seed);
        const Permutation P = random_permutation(30, 100 + seed);
        const Permutation P_inverse = P.inverse();
        SparseMatrix PA;
        std::vector<int> source;
        permute_symmetric_pattern(A, transpose_positions(A), P, P_inverse, PA, source);
        ASSERT_EQ(source.size(), static_cast<std::size_t>(A.nonZeros()));
        for (std::size_t k = 0; k < source.size(); ++k)  // the caller's gather
            PA.valuePtr()[k] = A.valuePtr()[source[k]];
        SparseMatrix expected;
        expected = A.twistedBy(P_inverse);
        ASSERT_TRUE(PA.isCompressed());
        ASSERT_EQ(PA.nonZeros(), expected.nonZeros());
        // The same storage, entry for entry: rows ascend in every column, and every value is
        // the one of A it stands for (A's values are distinct).
        for (int c = 0; c <= 30; ++c)
            EXPECT_EQ(PA.outerIndexPtr()[c], expected.outerIndexPtr()[c]);
        for (Eigen::Index k = 0; k < PA.nonZeros(); ++k)
        {
            EXPECT_EQ(PA.innerIndexPtr()[k], expected.innerIndexPtr()[k]) << "entry " << k;
            EXPECT_EQ(PA.valuePtr()[k], expected.valuePtr()[k]) << "entry " << k;
        }
        // PA(r, c) = A(P(r), P(c)).
        for (int c = 0; c < 30; ++c)
            for (SparseMatrix::InnerIterator it(PA, c); it; ++it)
                EXPECT_EQ(it.value(), A.coeff(P.indices()[it.row()], P.indices()[c]));
    }
}

TEST(TransposePositions, PointEveryEntryAtItsTranspose)
{
    const SparseMatrix A = random_symmetric(20, 0.25, 9);
    const std::vector<int> transposed = transpose_positions(A);
    ASSERT_EQ(transposed.size(), static_cast<std::size_t>(A.nonZeros()));
    for (int j = 0; j < 20; ++j)
        for (int k = A.outerIndexPtr()[j]; k < A.outerIndexPtr()[j + 1]; ++k)
        {
            const int t = transposed[static_cast<std::size_t>(k)];
            const int i = A.innerIndexPtr()[k];
            EXPECT_EQ(A.innerIndexPtr()[t], j);  // entry t is (j, i): row j ...
            EXPECT_TRUE(A.outerIndexPtr()[i] <= t && t < A.outerIndexPtr()[i + 1]);  // ... of column i
        }
}

TEST(TransposePositions, RefuseAPatternThatIsNotSymmetric)
{
    std::vector<std::pair<int, int>> path;
    for (int i = 1; i < 12; ++i)
        path.emplace_back(i, i - 1);
    SparseMatrix A = symmetric(12, path);
    A.insert(11, 0) = 1.0;  // below the diagonal only
    A.makeCompressed();
    EXPECT_THROW(transpose_positions(A), InvalidInput);
    // Every row as long as its column, and still not symmetric: a cycle 0 → 1 → 2 → 0 of single
    // entries, (1, 0), (2, 1) and (0, 2), beside the diagonal.
    std::vector<Eigen::Triplet<double>> t{{0, 0, 1}, {1, 1, 1}, {2, 2, 1}, {1, 0, 1}, {2, 1, 1}, {0, 2, 1}};
    SparseMatrix cycle(3, 3);
    cycle.setFromTriplets(t.begin(), t.end());
    cycle.makeCompressed();
    EXPECT_THROW(transpose_positions(cycle), InvalidInput);
}

TEST(PermuteSymmetricPattern, EmptyMatrix)
{
    const SparseMatrix A(0, 0);
    Permutation P(0);
    SparseMatrix PA;
    std::vector<int> source;
    permute_symmetric_pattern(A, transpose_positions(A), P, P, PA, source);
    EXPECT_EQ(PA.rows(), 0);
    EXPECT_TRUE(source.empty());
}

TEST(PermuteSymmetricPattern, IdentityKeepsTheMatrix)
{
    const SparseMatrix A = random_symmetric(25, 0.3, 7);
    Permutation P(25);
    P.setIdentity();
    SparseMatrix PA;
    std::vector<int> source;
    permute_symmetric_pattern(A, transpose_positions(A), P, P, PA, source);
    for (std::size_t k = 0; k < source.size(); ++k)
        EXPECT_EQ(source[k], static_cast<int>(k));
    EXPECT_TRUE(
        std::equal(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros(), PA.innerIndexPtr()));
}

}  // namespace
}  // namespace lapdeform::detail
