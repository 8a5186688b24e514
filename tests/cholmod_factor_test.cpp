// The CHOLMOD back ends' symbolic estimate of a factor (lib/src/detail/cholmod_factor.h) and the
// refusal of a factor that cannot fit.
#include "detail/address_space.h"
#include "detail/cholmod_factor.h"
#include "test_solvers.h"

#include <lapdeform/errors.h>

#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace lapdeform::detail {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// A random tree's graph Laplacian plus the identity: positive definite, and eliminated leaves
// first it fills in nothing, so L holds the diagonal and one entry per edge.
SparseMatrix random_tree_matrix(int n, unsigned seed)
{
    std::mt19937 rng(seed);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i)
        t.emplace_back(i, i, 1.0);
    for (int i = 1; i < n; ++i)
    {
        const int parent = std::uniform_int_distribution<int>(0, i - 1)(rng);
        t.emplace_back(i, i, 1.0);
        t.emplace_back(parent, parent, 1.0);
        t.emplace_back(i, parent, -1.0);
        t.emplace_back(parent, i, -1.0);
    }
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    return A;
}

// The memory estimate holds at least L's values and indices, 12 bytes per non-zero with 32-bit
// indices and 16 with 64-bit ones, and not far more than that and a copy of A.
void expect_estimate_covers(const CholmodFactor& factor, const SparseMatrix& A)
{
    constexpr double kMaxOverhead = 3.0;  // of the estimate over 16 bytes per entry of L and A
    const double entry = factor.wide_indices() ? 16.0 : 12.0;
    EXPECT_GE(factor.estimated_bytes(), entry * factor.factor_nonzeros());
    EXPECT_LE(factor.estimated_bytes(),
              kMaxOverhead * 16.0 * (factor.factor_nonzeros() + static_cast<double>(A.nonZeros())));
}

// The analysis counts, before any numeric work, the non-zeros of L: on a tree exactly the 2n − 1
// that minimum degree leaves (no fill), on grids' systems as many as Eigen's LDLᵀ stores, whose
// AMD is an independent implementation of the same algorithm, to within the orderings' ties.
TEST(CholmodFactor, AnalysisCountsTheFactorsNonZerosBeforeFactoring)
{
    constexpr double kOrderingTies = 0.1;  // relative difference of two AMD implementations' fill
    for (bool wide : {false, true})
        for (SolverKind kind : {SolverKind::CholmodSimplicial, SolverKind::Cholmod})
        {
            SCOPED_TRACE(std::string(wide ? "64" : "32") + "-bit indices");
            const SparseMatrix tree = random_tree_matrix(2000, 41);
            CholmodFactor exact(kind, Ordering::AMD, wide);
            exact.analyze(tree);
            EXPECT_EQ(exact.factor_nonzeros(), 2.0 * 2000 - 1);
            expect_estimate_covers(exact, tree);
            exact.factorize(tree);
            for (const SparseMatrix& A : {squared_grid_laplacian(30, 2), squared_grid_laplacian(12, 3)})
            {
                CholmodFactor factor(kind, Ordering::AMD, wide);
                factor.analyze(A);
                Eigen::SimplicialLDLT<SparseMatrix> ldlt;
                ldlt.analyzePattern(A);
                ldlt.factorize(A);
                const double stored = static_cast<double>(ldlt.matrixL().nestedExpression().nonZeros()) +
                                      static_cast<double>(A.rows());  // with its unit diagonal
                EXPECT_NEAR(factor.factor_nonzeros(), stored, kOrderingTies * stored) << "order " << A.rows();
                expect_estimate_covers(factor, A);
                factor.factorize(A);
            }
        }
}

// Factors with 32-bit and with 64-bit indices are the same factor: every path (simplicial,
// supernodal, the simplicial copy of `Auto`, a refactorisation, a failed factorisation) solves
// alike. Small factors keep 32-bit indices unless told otherwise.
TEST(CholmodFactor, SixtyFourBitIndicesSolveAsThirtyTwoBitOnes)
{
    constexpr double kRoundoff = 1e-12;
    const SparseMatrix A = squared_grid_laplacian(12, 3);
    const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(
        A.rows(), 3, [](Eigen::Index i, Eigen::Index j) { return std::sin(0.37 * double(i + 7 * j)); });
    for (SolverKind kind : {SolverKind::Auto, SolverKind::CholmodSimplicial, SolverKind::Cholmod})
    {
        CholmodFactor narrow(kind, Ordering::Auto), wide(kind, Ordering::Auto, true);
        for (CholmodFactor* factor : {&narrow, &wide})
        {
            factor->analyze(A);
            const SparseMatrix negative = -A;
            EXPECT_THROW(factor->factorize(negative), SolverError);
            factor->factorize(A);
        }
        EXPECT_FALSE(narrow.wide_indices());
        EXPECT_TRUE(wide.wide_indices());
        EXPECT_EQ(narrow.factor_nonzeros(), wide.factor_nonzeros());
        for (int solve = 0; solve < 3; ++solve)  // `Auto`: the supernodal factor, then the copy
        {
            Eigen::MatrixXd X, Y;
            narrow.solve(B, X);
            wide.solve(B, Y);
            EXPECT_LT((X - Y).cwiseAbs().maxCoeff(), kRoundoff * X.cwiseAbs().maxCoeff());
            EXPECT_LT((A * Y - B).norm() / B.norm(), kRoundoff);
        }
    }
}

// A soft address-space limit, lowered for the scope and restored after it.
class AddressSpaceLimit
{
  public:
    explicit AddressSpaceLimit(rlim_t bytes)
    {
        getrlimit(RLIMIT_AS, &saved_);
        rlimit lowered = saved_;
        lowered.rlim_cur = bytes;
        set_ = setrlimit(RLIMIT_AS, &lowered) == 0;
    }
    ~AddressSpaceLimit() { setrlimit(RLIMIT_AS, &saved_); }
    AddressSpaceLimit(const AddressSpaceLimit&) = delete;
    AddressSpaceLimit& operator=(const AddressSpaceLimit&) = delete;
    bool set() const { return set_; }

  private:
    rlimit saved_{};
    bool set_ = false;
};

// With less address space left than the factor needs, the analysis refuses, in one line stating
// the estimate, and without factoring; with the limit lifted the same
// system factors.
TEST(CholmodFactor, RefusesAFactorThatDoesNotFitInTheAddressSpace)
{
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit this test sets";
#else
    const SparseMatrix A = squared_grid_laplacian(26, 3);
    CholmodFactor unlimited(SolverKind::Cholmod, Ordering::AMD);
    unlimited.analyze(A);
    const double needed = unlimited.estimated_bytes();
    constexpr double kLeft = 0.5;  // of the estimate left in the address space
    std::string message;
    {
        const AddressSpaceLimit limit(static_cast<rlim_t>(mapped_bytes() + kLeft * needed));
        ASSERT_TRUE(limit.set());
        ASSERT_LT(static_cast<double>(available_memory()), needed);
        CholmodFactor limited(SolverKind::Cholmod, Ordering::AMD);
        try
        {
            limited.analyze(A);
            ADD_FAILURE() << "a factor of " << needed << " bytes passed the analysis";
        }
        catch (const TooLargeError& e)
        {
            message = e.what();
            // The factor does not know the options: the Deformer adds the changes.
            EXPECT_TRUE(e.suggestions().empty());
            EXPECT_EQ(e.problem(), message);
        }
        EXPECT_EQ(limited.factor_nonzeros(), 0.0);
    }
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find("needs an estimated"), std::string::npos) << message;
    EXPECT_NE(message.find("MiB"), std::string::npos) << message;
    unlimited.factorize(A);
#endif
}

}  // namespace
}  // namespace lapdeform::detail
