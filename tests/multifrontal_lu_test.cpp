// The solver module's multifrontal LU (lib/src/detail/multifrontal_lu.h), against dense LU and
// sparse Cholesky solutions.
#include "detail/multifrontal_lu.h"
#include "detail/sparse_symbolic.h"  // Permutation

#include <lapdeform/laplacian.h>
#include <lapdeform/shapes.h>

#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace lapdeform::detail {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// A solution's error relative to the largest entry of the reference, on well-conditioned systems.
constexpr double kTolerance = 1e-11;
constexpr double kThreshold = 0.01;  // the solver module's pivot threshold

// A matrix with a random symmetric pattern (each lower entry with probability `density`) and
// unrelated values in the two triangles, uniform in [-1, 1]; its diagonal is `diagonal` plus
// such a value.
SparseMatrix random_matrix(int n, double density, double diagonal, unsigned seed)
{
    std::mt19937 rng(seed);
    std::bernoulli_distribution present(density);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    std::vector<Eigen::Triplet<double>> t;
    for (int j = 0; j < n; ++j)
    {
        t.emplace_back(j, j, diagonal + value(rng));
        for (int i = j + 1; i < n; ++i)
            if (present(rng))
            {
                t.emplace_back(i, j, value(rng));
                t.emplace_back(j, i, value(rng));
            }
    }
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    return A;
}

// P⁻¹AP for Eigen's AMD ordering P of A's pattern, as the solver module factors it.
SparseMatrix amd_ordered(const SparseMatrix& A)
{
    Permutation P;
    Eigen::AMDOrdering<int>()(A, P);
    SparseMatrix PA;
    PA = A.twistedBy(P.inverse());
    PA.makeCompressed();
    return PA;
}

// X with A·X = B from a factored LU, four columns a pass.
Eigen::MatrixXd solve(const MultifrontalLU& lu, const Eigen::MatrixXd& B)
{
    constexpr int k = MultifrontalLU::kPassColumns;
    Eigen::MatrixXd X(B.rows(), B.cols());
    MultifrontalLU::Pass pass(B.rows(), k);
    for (Eigen::Index j = 0; j < B.cols(); j += k)
    {
        const Eigen::Index width = std::min<Eigen::Index>(k, B.cols() - j);
        pass.setZero();
        pass.leftCols(width) = B.middleCols(j, width);
        lu.solve_in_place(pass);
        X.middleCols(j, width) = pass.leftCols(width);
    }
    return X;
}

Eigen::MatrixXd random_columns(Eigen::Index rows, Eigen::Index columns, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    return Eigen::MatrixXd::NullaryExpr(rows, columns, [&] { return value(rng); });
}

// The non-zeros of the Cholesky factor of a matrix with A's pattern, by elimination: a
// diagonally dominant matrix with that pattern, factored in A's order (no value cancels).
double cholesky_factor_nonzeros(const SparseMatrix& A)
{
    SparseMatrix M = A;
    for (int j = 0; j < M.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(M, j); it; ++it)
            it.valueRef() = it.row() == it.col() ? 10.0 * static_cast<double>(M.rows()) : 1.0;
    const Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success);
    return static_cast<double>(SparseMatrix(llt.matrixL()).nonZeros());
}

double relative_error(const Eigen::MatrixXd& X, const Eigen::MatrixXd& reference)
{
    return (X - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff();
}

TEST(MultifrontalLU, SolvesNonsymmetricSystemsAsADenseLU)
{
    for (unsigned seed : {1u, 2u, 3u})
    {
        SCOPED_TRACE("seed " + std::to_string(seed));
        const SparseMatrix A = amd_ordered(random_matrix(150, 0.03, 4.0, seed));
        MultifrontalLU lu;
        lu.analyze(A);
        EXPECT_FALSE(lu.two_threads());  // too little work
        ASSERT_TRUE(lu.factorize(A, kThreshold));
        EXPECT_LT(lu.supernodes(), A.cols());  // columns grouped
        EXPECT_EQ(lu.cholesky_nonzeros(), cholesky_factor_nonzeros(A));
        // L and U each hold at least the Cholesky factor's pattern, the diagonal stored once.
        EXPECT_GE(lu.stored_values(), 2.0 * lu.cholesky_nonzeros() - static_cast<double>(A.cols()));
        const Eigen::MatrixXd B = random_columns(A.rows(), 7, seed);
        const Eigen::MatrixXd expected = Eigen::PartialPivLU<Eigen::MatrixXd>(Eigen::MatrixXd(A)).solve(B);
        EXPECT_LT(relative_error(solve(lu, B), expected), kTolerance);
    }
}

TEST(MultifrontalLU, RefactorsNewValuesWithTheSameAnalysis)
{
    const SparseMatrix A = amd_ordered(random_matrix(80, 0.05, 3.0, 7));
    SparseMatrix twice = A;
    for (int k = 0; k < twice.nonZeros(); ++k)
        twice.valuePtr()[k] *= 1.0 + 0.01 * (k % 5);  // the same pattern, other values
    MultifrontalLU lu;
    lu.analyze(A);
    const Eigen::MatrixXd B = random_columns(A.rows(), 3, 8);
    for (const SparseMatrix* M : {&A, static_cast<const SparseMatrix*>(&twice), &A})
    {
        ASSERT_TRUE(lu.factorize(*M, kThreshold));
        EXPECT_LT(relative_error(solve(lu, B), Eigen::MatrixXd(*M).partialPivLu().solve(B)), kTolerance);
    }
}

// A dense pattern is one supernode: with no diagonal at all, every pivot comes from another of
// its rows, and the solution is still a dense LU's.
TEST(MultifrontalLU, PivotsOnOtherRowsOfTheSupernode)
{
    constexpr int n = 9;
    Eigen::MatrixXd dense = random_columns(n, n, 11);
    dense.diagonal().setZero();
    SparseMatrix A = dense.sparseView(0.0, 0.0);
    for (int j = 0; j < n; ++j)
        A.coeffRef(j, j) = 0.0;  // stored, so the pattern is full
    A.makeCompressed();
    MultifrontalLU lu;
    lu.analyze(A);
    EXPECT_EQ(lu.supernodes(), 1);
    ASSERT_TRUE(lu.factorize(A, kThreshold));
    const Eigen::MatrixXd B = random_columns(n, 4, 12);
    EXPECT_LT(relative_error(solve(lu, B), dense.partialPivLu().solve(B)), kTolerance);
}

// An arrow pointing at its last column: each other column is a supernode of its own, so a
// diagonal below the threshold has no row of its supernode to take over. Without a threshold
// the same diagonal pivots are taken, and solve the system.
TEST(MultifrontalLU, ReportsAColumnWithNoPivotInItsSupernode)
{
    constexpr int n = 8;
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i + 1 < n; ++i)
    {
        t.emplace_back(i, i, 1e-3);
        t.emplace_back(n - 1, i, 1.0);
        t.emplace_back(i, n - 1, 2.0);
    }
    t.emplace_back(n - 1, n - 1, 1.0);
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    MultifrontalLU lu;
    lu.analyze(A);
    EXPECT_FALSE(lu.factorize(A, kThreshold));
    ASSERT_TRUE(lu.factorize(A, 0.0));
    const Eigen::MatrixXd B = random_columns(n, 2, 13);
    EXPECT_LT((Eigen::MatrixXd(A) * solve(lu, B) - B).cwiseAbs().maxCoeff(), kTolerance);
}

TEST(MultifrontalLU, ReportsASingularOrNonFiniteMatrix)
{
    SparseMatrix A = amd_ordered(random_matrix(40, 0.1, 3.0, 17));
    MultifrontalLU lu;
    lu.analyze(A);
    SparseMatrix zero_column = A;
    for (Eigen::Index k = zero_column.outerIndexPtr()[5]; k < zero_column.outerIndexPtr()[6]; ++k)
        zero_column.valuePtr()[k] = 0.0;
    EXPECT_FALSE(lu.factorize(zero_column, kThreshold));
    SparseMatrix infinite = A;
    infinite.valuePtr()[0] = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(lu.factorize(infinite, kThreshold));
    EXPECT_TRUE(lu.factorize(A, kThreshold));
    // A NaN below the diagonal, where the pivot itself is fine.
    SparseMatrix nan(2, 2);
    nan.insert(0, 0) = 1.0;
    nan.insert(1, 0) = std::numeric_limits<double>::quiet_NaN();
    nan.insert(0, 1) = 0.0;
    nan.insert(1, 1) = 1.0;
    nan.makeCompressed();
    lu.analyze(nan);
    EXPECT_FALSE(lu.factorize(nan, kThreshold));
    // Without a threshold a zero pivot is still refused. Column 0 of this regular arrow is a
    // supernode of its own, with a zero diagonal.
    SparseMatrix arrow(3, 3);
    for (const auto& [i, j, v] : std::vector<std::tuple<int, int, double>>{
             {0, 0, 0.0}, {2, 0, 1.0}, {1, 1, 1.0}, {2, 1, 1.0}, {0, 2, 1.0}, {1, 2, 1.0}, {2, 2, 1.0}})
        arrow.insert(i, j) = v;
    arrow.makeCompressed();
    lu.analyze(arrow);
    EXPECT_EQ(lu.supernodes(), 2);
    EXPECT_FALSE(lu.factorize(arrow, 0.0));
}

// The deformation system of the report, LᵀL plus a soft constraint on a tenth of the vertices,
// is symmetric positive definite: its LU solves it as a Cholesky factorisation does.
TEST(MultifrontalLU, SolvesTheDeformationSystemAsCholesky)
{
    const Mesh mesh = make_icosphere(3);
    const SparseMatrix L = laplacian_matrix(mesh, {Weighting::Uniform}).L;
    SparseMatrix A = L.transpose() * L;
    for (int i = 0; i < A.rows(); i += 10)
        A.coeffRef(i, i) += 1.0;
    A = amd_ordered(A);
    MultifrontalLU lu;
    lu.analyze(A);
    ASSERT_TRUE(lu.factorize(A, kThreshold));
    const Eigen::MatrixXd B = random_columns(A.rows(), 3, 19);
    const Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(A);
    ASSERT_EQ(ldlt.info(), Eigen::Success);
    EXPECT_LT(relative_error(solve(lu, B), ldlt.solve(B)), 1e-9);
}

// A five-point grid of `side` × `side` nodes, `unknowns` per node (1 or 2), with unrelated values
// in the two triangles, in AMD's order: enough work for two threads. With one unknown a node's
// diagonal is 5 ± 1 against neighbours of at most 1. With two, a node's block is [[ε, 1], [1, ε]]
// against neighbours of at most 0.1, so its first column pivots on the second row.
SparseMatrix grid_matrix(int side, int unknowns, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    std::vector<Eigen::Triplet<double>> t;
    const double coupling = unknowns == 1 ? 1.0 : 0.1;
    const auto node = [side](int x, int y) { return x + side * y; };
    const auto couple = [&](int a, int b) {  // every unknown of node a with every one of node b
        for (int i = 0; i < unknowns; ++i)
            for (int j = 0; j < unknowns; ++j)
            {
                t.emplace_back(unknowns * a + i, unknowns * b + j, coupling * value(rng));
                t.emplace_back(unknowns * b + j, unknowns * a + i, coupling * value(rng));
            }
    };
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
        {
            const int a = node(x, y);
            if (unknowns == 1)
                t.emplace_back(a, a, 5.0 + value(rng));
            else
            {
                t.emplace_back(2 * a, 2 * a, 1e-4 * value(rng));
                t.emplace_back(2 * a + 1, 2 * a + 1, 1e-4 * value(rng));
                t.emplace_back(2 * a + 1, 2 * a, 1.0 + 0.1 * value(rng));
                t.emplace_back(2 * a, 2 * a + 1, 1.0 + 0.1 * value(rng));
            }
            if (x + 1 < side)
                couple(a, node(x + 1, y));
            if (y + 1 < side)
                couple(a, node(x, y + 1));
        }
    const int n = unknowns * side * side;
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    return amd_ordered(A);
}

// Factors A (well conditioned, so the residual shows the solution's error) into `lu` on two
// threads and solves A·X = B; a factor on one thread must solve it bit for bit the same.
void expect_solves_on_two_threads(const SparseMatrix& A, const Eigen::MatrixXd& B,
                                  MultifrontalLU& lu)
{
    lu.analyze(A, 2);
    ASSERT_TRUE(lu.two_threads());
    ASSERT_TRUE(lu.factorize(A, kThreshold));
    const Eigen::MatrixXd X = solve(lu, B);
    EXPECT_LT(relative_error(A * X, B), kTolerance);
    MultifrontalLU one;
    one.analyze(A, 1);
    EXPECT_FALSE(one.two_threads());
    ASSERT_TRUE(one.factorize(A, kThreshold));
    EXPECT_EQ(one.off_diagonal_pivots(), lu.off_diagonal_pivots());
    EXPECT_TRUE(solve(one, B) == X);
}

TEST(MultifrontalLU, FactorsOnTwoThreads)
{
    if (std::thread::hardware_concurrency() < 2)
        GTEST_SKIP() << "one core: the LU keeps to one thread";
    const SparseMatrix A = grid_matrix(50, 1, 23);  // diagonally dominant
    const Eigen::MatrixXd B = random_columns(A.rows(), 5, 24);
    MultifrontalLU lu;
    ASSERT_NO_FATAL_FAILURE(expect_solves_on_two_threads(A, B, lu));
    EXPECT_EQ(lu.off_diagonal_pivots(), 0);
    // A column of zeros, wherever it falls, stops the factorisation; the same analysis then
    // factors good values again.
    for (int column = 0; column < A.cols(); column += static_cast<int>(A.cols()) / 7)
    {
        SparseMatrix zero_column = A;
        for (Eigen::Index k = A.outerIndexPtr()[column]; k < A.outerIndexPtr()[column + 1]; ++k)
            zero_column.valuePtr()[k] = 0.0;
        EXPECT_FALSE(lu.factorize(zero_column, kThreshold)) << "column " << column;
    }
    ASSERT_TRUE(lu.factorize(A, kThreshold));
    EXPECT_LT(relative_error(A * solve(lu, B), B), kTolerance);
}

// Two unknowns per node, each node's first with a diagonal far below the threshold: pivots from
// the node's other row, on both threads.
TEST(MultifrontalLU, PivotsOffTheDiagonalOnTwoThreads)
{
    if (std::thread::hardware_concurrency() < 2)
        GTEST_SKIP() << "one core: the LU keeps to one thread";
    const SparseMatrix A = grid_matrix(36, 2, 29);
    MultifrontalLU lu;
    ASSERT_NO_FATAL_FAILURE(expect_solves_on_two_threads(A, random_columns(A.rows(), 3, 30), lu));
    EXPECT_GE(lu.off_diagonal_pivots(), A.cols() / 2);
}

// Separate components: two grids (each thread one of them), and many small blocks, a forest
// of thousands of trees, which the split must not spend long on.
TEST(MultifrontalLU, FactorsAForest)
{
    const SparseMatrix grid = grid_matrix(40, 1, 31);
    const auto n = static_cast<int>(grid.cols());
    std::vector<Eigen::Triplet<double>> t;
    for (int j = 0; j < n; ++j)
        for (SparseMatrix::InnerIterator it(grid, j); it; ++it)
        {
            t.emplace_back(static_cast<int>(it.row()), j, it.value());
            t.emplace_back(n + static_cast<int>(it.row()), n + j, it.value());
        }
    SparseMatrix two(2 * n, 2 * n);
    two.setFromTriplets(t.begin(), t.end());
    two.makeCompressed();
    const Eigen::MatrixXd B = random_columns(two.rows(), 2, 32);
    MultifrontalLU lu;
    lu.analyze(two);
    ASSERT_TRUE(lu.factorize(two, kThreshold));
    EXPECT_LT(relative_error(two * solve(lu, B), B), kTolerance);

    constexpr int blocks = 25000, size = 4;
    std::mt19937 rng(33);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    t.clear();
    for (int b = 0; b < blocks; ++b)
        for (int i = 0; i < size; ++i)
            for (int j = 0; j < size; ++j)
                t.emplace_back(size * b + i, size * b + j, (i == j ? 5.0 : 0.0) + value(rng));
    SparseMatrix many(size * blocks, size * blocks);
    many.setFromTriplets(t.begin(), t.end());
    many.makeCompressed();
    lu.analyze(many);
    ASSERT_TRUE(lu.factorize(many, kThreshold));
    const Eigen::MatrixXd C = random_columns(many.rows(), 1, 34);
    EXPECT_LT(relative_error(many * solve(lu, C), C), kTolerance);
}

TEST(MultifrontalLU, EmptyAndOneByOne)
{
    MultifrontalLU lu;
    lu.analyze(SparseMatrix(0, 0));
    EXPECT_TRUE(lu.factorize(SparseMatrix(0, 0), kThreshold));
    EXPECT_EQ(lu.supernodes(), 0);
    SparseMatrix one(1, 1);
    one.insert(0, 0) = -2.0;
    one.makeCompressed();
    lu.analyze(one);
    ASSERT_TRUE(lu.factorize(one, kThreshold));
    const Eigen::MatrixXd B = (Eigen::MatrixXd(1, 2) << 3.0, -4.0).finished();
    EXPECT_LT((solve(lu, B) - B / -2.0).cwiseAbs().maxCoeff(), kTolerance);
}

}  // namespace
}  // namespace lapdeform::detail
