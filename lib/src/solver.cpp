#include <lapdeform/errors.h>
#include <lapdeform/solver.h>

#include "detail/address_space.h"
#include "detail/multifrontal_lu.h"
#include "detail/sparse_symbolic.h"
#if LAPDEFORM_HAS_CHOLMOD
#include "detail/cholmod_factor.h"
#endif

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

// EigenLU and PermutedLU use SparseLU's protected members and Eigen's internal AMD as Eigen 3.4
// has them.
#if !EIGEN_VERSION_AT_LEAST(3, 4, 0) || EIGEN_VERSION_AT_LEAST(3, 4, 90)
#error "lapdeform's LU back end is written against Eigen 3.4's SparseLU"
#endif

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace lapdeform {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using EigenCholesky = Eigen::SimplicialLDLT<SparseMatrix>;
// The LU's fallback, SparseLU, factors the AMD-permuted matrix P⁻¹AP in its natural column
// order: on the structurally symmetric deformation systems this fills in 40 % less than its own
// COLAMD and factors about 4× faster (tiger, LᵀL + SᵀS, measured with Eigen's default pivoting:
// 15 ms against 58 ms). SparseLU with Eigen::AMDOrdering instead is far worse (730 ms).
using SparseLU = Eigen::SparseLU<SparseMatrix, Eigen::NaturalOrdering<int>>;

// Solves of at most this many right-hand sides share one pass over an LU factor.
constexpr int kLUPassColumns = detail::MultifrontalLU::kPassColumns;
using Pass = detail::MultifrontalLU::Pass;

// SparseLU with its storage sized by the caller. SparseLU allocates `fillfactor` × nnz(A)
// entries for L's and U's values before it factors (default 20) and grows them when the factor
// outgrows that; Eigen 3.4's growth frees memory it still uses when an allocation fails, so a
// factor that outgrows its first storage on an exhausted address space can crash (VGL of the
// creature under `ulimit -v 350000`, when SparseLU was the LU's first choice: a double free).
//
// Its solve reads the factor once for up to four right-hand sides. SparseLU's own solve runs its
// dense kernels on every supernode (a few columns each here) and reads U's entries outside the
// supernodes once per right-hand side; the factor of the tiger's LᵀL + S is 6 MB.
class EigenLU : public SparseLU
{
  public:
    // The factorisation updates panels of this many columns at once (Eigen's default is 16):
    // with full panels (below), 8 factored the tiger's system faster and larger ones as fast
    // (docs/performance.md, measured while SparseLU was the LU's first choice).
    static constexpr int kPanelColumns = 8;

    EigenLU() { m_perfv.panel_size = kPanelColumns; }

    void set_fill_factor(Eigen::Index fill) { m_perfv.fillfactor = fill; }

    // SparseLU's analysis of an n × n matrix factored in its own column order, in O(n).
    // `analyzePattern` copies the matrix and builds its column elimination tree, which
    // `factorize` reads for one thing only: it ends each panel of columns before a leaf of the
    // tree. Every column's structure it finds itself, whatever the pivots. Given a chain
    // (column j's parent is j + 1, so the first column is the one leaf), every panel is full.
    // Pc stays the identity (only `analyzePattern` postorders the columns).
    void analyze_in_order(Eigen::Index n)
    {
        m_perm_c.resize(0);
        m_etree = IndexVector::LinSpaced(n, 1, static_cast<int>(n));
        m_analysisIsOk = true;
    }

    // X ← U⁻¹ L⁻¹ X, with X in SparseLU's row order (its pivots Pr) and the solution in its
    // column order (Pc, the identity after `analyze_in_order`): each row of X holds one
    // unknown's right-hand sides.
    void solve_in_place(Pass& X) const
    {
        const SCMatrix& L = m_Lstore;  // supernodes: L below U on the diagonal blocks
        const double* values = L.valuePtr();
        const int* column_start = L.colIndexPtr();
        const int* rows = L.rowIndex();
        const int* row_start = L.rowIndexPtr();
        const int* first = L.supToCol();
        const Eigen::Index supernodes = L.nsuper() + 1;
        for (Eigen::Index k = 0; k < supernodes; ++k)  // forward: L is unit lower triangular
        {
            const int f = first[k], width = first[k + 1] - f;
            const int height = row_start[f + 1] - row_start[f];  // the diagonal block's rows first
            const int* row = rows + row_start[f];
            for (int c = 0; c < width; ++c)
            {
                const double* l = values + column_start[f + c];  // column f + c, `height` rows
                const Eigen::Matrix<double, 1, kLUPassColumns> x = X.row(f + c);
                for (int r = c + 1; r < height; ++r)
                    X.row(row[r]) -= l[r] * x;
            }
        }
        const int* u_start = m_Ustore.outerIndexPtr();  // U above the blocks, by column
        const int* u_row = m_Ustore.innerIndexPtr();
        const double* u_value = m_Ustore.valuePtr();
        for (Eigen::Index k = supernodes - 1; k >= 0; --k)  // backward
        {
            const int f = first[k], width = first[k + 1] - f;
            for (int c = width - 1; c >= 0; --c)
            {
                const double* u = values + column_start[f + c];  // its block's rows f, f + 1, …
                X.row(f + c) /= u[c];
                const Eigen::Matrix<double, 1, kLUPassColumns> x = X.row(f + c);
                for (int r = 0; r < c; ++r)
                    X.row(f + r) -= u[r] * x;
                for (int e = u_start[f + c]; e < u_start[f + c + 1]; ++e)
                    X.row(u_row[e]) -= u_value[e] * x;
            }
        }
    }
};
// The first storage's margin over the Cholesky factor's non-zeros: with diagonal pivots, L's
// supernodal values (SparseLU's largest array) held 1.06–1.14 of them on the tiger, Igea and an
// icosphere, U's outside the supernodes 0.85–0.94 and L's row indices 0.06–0.22 (for which
// SparseLU allocates a quarter as much).
constexpr double kLUStorageMargin = 1.25;
constexpr double kSparseLUDefaultFill = 20.0;  // SparseLU's own fill factor
// Threshold partial pivoting: both LUs keep a column's diagonal pivot unless it is below this
// fraction of the column's largest entry (SuperLU's advice for symmetric patterns). A positive
// definite matrix has |a_ij| ≤ √(a_ii·a_jj), so the pivots leave the diagonal only where
// diagonal entries differ by more than 10⁴ (and diagonal pivots of such a matrix are stable
// anyway): on the deformation systems the factor fills in as the AMD ordering planned. Eigen's
// default of 1 pivots off the diagonal wherever an entry beats it (tiger: 8 % more non-zeros).
constexpr double kLUPivotThreshold = 0.01;
using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

std::string describe(Eigen::ComputationInfo info)
{
    switch (info)
    {
        case Eigen::Success:
            return "success";
        case Eigen::NumericalIssue:
            return "numerical issue (the matrix is singular or not positive definite)";
        case Eigen::NoConvergence:
            return "no convergence";
        case Eigen::InvalidInput:
            return "invalid input";
    }
    return "unknown failure";
}

// The LU of the AMD-permuted matrix P⁻¹AP: lapdeform's multifrontal LU, which pivots within
// supernodes, and where a column finds no pivot there, Eigen's SparseLU on the same matrix,
// whose partial pivoting reaches every row. On the deformation systems the multifrontal LU
// factors in less than half SparseLU's time (tiger, LᵀL + S: 4.9–5.6 against 12.0–12.1 ms on
// one thread, docs/performance.md). The analysis keeps the permuted pattern and, per entry of
// P⁻¹AP, the entry of A it holds: a factorisation then gathers A's values into place instead
// of permuting the matrix again.
struct PermutedLU
{
    detail::MultifrontalLU multifrontal;
    std::optional<EigenLU> sparse_lu;  // made when the multifrontal LU finds no pivot
    bool factored_by_sparse_lu = false;
    Permutation P, P_inverse;
    SparseMatrix PA;
    std::vector<int> source;  // PA.valuePtr()[j] = A.valuePtr()[source[j]]
    bool storage_checked = false;  // whether the address space held the factor's storage

    void analyze(const SparseMatrix& A)
    {
        // AMD on a copy of A's pattern: the routine behind Eigen's AMDOrdering (internal, but
        // the one the functor calls) wants both triangles and the diagonal, which A already
        // stores, where the functor would first form A + Aᵀ or expand a triangle. It works in
        // the copy with a fifth more entries and 2n of room, and never reads its values: held
        // as bytes and reserved up front, the copy is made once.
        assert(A.isCompressed());
        const std::vector<int> transposed = detail::transpose_positions(A);  // checks symmetry
        const Eigen::Index n = A.cols(), stored = A.nonZeros();
        Eigen::SparseMatrix<char, Eigen::ColMajor, int> pattern(n, n);
        pattern.reserve(stored + stored / 5 + 2 * n);
        pattern.resizeNonZeros(stored);
        std::copy_n(A.outerIndexPtr(), n + 1, pattern.outerIndexPtr());
        std::copy_n(A.innerIndexPtr(), stored, pattern.innerIndexPtr());
        Eigen::internal::minimum_degree_ordering(pattern, P);
        P_inverse = P.inverse();
        detail::permute_symmetric_pattern(A, transposed, P, P_inverse, PA, source);
        multifrontal.analyze(PA);
        sparse_lu.reset();
        factored_by_sparse_lu = false;
        storage_checked = false;
    }

    // \throw std::bad_alloc when the address space cannot hold the factor's storage
    void factorize(const SparseMatrix& A)
    {
        assert(A.isCompressed() && A.nonZeros() == static_cast<Eigen::Index>(source.size()));
        if (!storage_checked)  // later factorisations reuse it
            detail::require_address_space(multifrontal.value_bytes());
        storage_checked = true;
        gather(A);
        factored_by_sparse_lu = false;
        if (multifrontal.factorize(PA, kLUPivotThreshold))
            return;
        // The fallback pivots off the symmetric structure, so the factor's size is not known
        // in advance: SparseLU's first storage (SparseLU_Memory.h, memInit: fill × nnz(A)
        // values and row indices of U, as many values of L, a quarter as many row indices of
        // L) is its default or the symmetric structure's with a margin, whichever is larger,
        // checked against the address space before SparseLU is made (the multifrontal LU has
        // released its storage).
        if (!sparse_lu)
        {
            const double entries = static_cast<double>(std::max<Eigen::Index>(PA.nonZeros(), 1));
            const double fill = std::max(
                kSparseLUDefaultFill,
                std::ceil(kLUStorageMargin * multifrontal.cholesky_nonzeros() / entries));
            detail::require_address_space(
                static_cast<std::size_t>(fill * entries * (2 * sizeof(double) + 1.25 * sizeof(int))));
            sparse_lu.emplace();
            sparse_lu->setPivotThreshold(kLUPivotThreshold);
            sparse_lu->set_fill_factor(static_cast<Eigen::Index>(fill));
            sparse_lu->analyze_in_order(PA.cols());
        }
        try
        {
            sparse_lu->factorize(PA);
        }
        catch (...)  // out of memory: Eigen's storage is then not fit to be used again
        {
            sparse_lu.reset();
            throw;
        }
        factored_by_sparse_lu = true;
    }

    Eigen::ComputationInfo info() const
    {
        return factored_by_sparse_lu ? sparse_lu->info() : Eigen::Success;
    }

    double factor_nonzeros() const
    {
        // Either way L's and U's, each with its diagonal: without the explicit zeros of the
        // multifrontal LU's relaxed supernodes.
        return factored_by_sparse_lu ? static_cast<double>(sparse_lu->nnzL() + sparse_lu->nnzU())
                                     : 2.0 * multifrontal.cholesky_nonzeros();
    }

    // X with A·X = B: B's rows in the factor's row order (P, then the LU's pivots), solved,
    // and returned from its column order (SparseLU's Pc, then P), four columns a pass.
    Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const
    {
        const Eigen::Index n = B.rows();
        const int* p = P.indices().data();
        const int* pivot_row =
            factored_by_sparse_lu ? sparse_lu->rowsPermutation().indices().data() : nullptr;
        const int* column =
            factored_by_sparse_lu ? sparse_lu->colsPermutation().indices().data() : nullptr;
        Eigen::MatrixXd X(n, B.cols());
        Pass pass(n, kLUPassColumns);
        for (Eigen::Index j = 0; j < B.cols(); j += kLUPassColumns)
        {
            const Eigen::Index width = std::min<Eigen::Index>(kLUPassColumns, B.cols() - j);
            pass.setZero();
            for (Eigen::Index i = 0; i < n; ++i)
                pass.row(pivot_row ? pivot_row[i] : i).head(width) = B.row(p[i]).segment(j, width);
            if (factored_by_sparse_lu)
                sparse_lu->solve_in_place(pass);
            else
                multifrontal.solve_in_place(pass);
            for (Eigen::Index i = 0; i < n; ++i)
                X.row(p[i]).segment(j, width) = pass.row(column ? column[i] : i).head(width);
        }
        return X;
    }

    // PA's values from A's.
    void gather(const SparseMatrix& A)
    {
        const double* values = A.valuePtr();
        for (std::size_t j = 0; j < source.size(); ++j)
            PA.valuePtr()[j] = values[source[j]];
    }
};

#if LAPDEFORM_HAS_CHOLMOD
using Cholmod = detail::CholmodFactor;
#else
struct Cholmod  // never constructed: `solver_available` refuses the CHOLMOD kinds first
{
};
#endif

}  // namespace

bool solver_available(SolverKind kind)
{
    if (kind == SolverKind::Cholmod || kind == SolverKind::CholmodSimplicial)
        return LAPDEFORM_HAS_CHOLMOD != 0;
    return true;
}

struct LinearSolver::Impl
{
    // Eigen's solvers are neither copyable nor movable: constructed in place, owned by pointer.
    std::variant<std::monostate, EigenCholesky, PermutedLU, Cholmod> backend;
    Eigen::Index n = 0;
    bool factorized = false;
};

LinearSolver::LinearSolver(SolverKind kind, Ordering ordering)
    : requested_(kind), kind_(kind), requested_ordering_(ordering), ordering_(ordering),
      impl_(std::make_unique<Impl>())
{
    if (!solver_available(kind))
        throw InvalidInput("LinearSolver: the CHOLMOD solvers need a lapdeform built with SuiteSparse "
                           "(libsuitesparse-dev)");
    if (ordering == Ordering::METIS && (kind == SolverKind::Cholesky || kind == SolverKind::LU))
        throw InvalidInput("LinearSolver: the metis ordering needs a CHOLMOD solver (Eigen's "
                           "LDLT and the LU order by AMD)");
}

LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;

Eigen::Index LinearSolver::size() const { return impl_->n; }

void LinearSolver::analyze(const SparseMatrix& A)
{
    assert(A.rows() == A.cols());
    Impl& d = *impl_;
    d.n = 0;
    d.factorized = false;
    kind_ = requested_ == SolverKind::Auto && !solver_available(SolverKind::Cholmod) ? SolverKind::Cholesky
                                                                                    : requested_;
    ordering_ = requested_ordering_ == Ordering::Auto ? Ordering::AMD : requested_ordering_;
    switch (kind_)
    {
        case SolverKind::Cholesky:
            d.backend.emplace<EigenCholesky>().analyzePattern(A);
            break;
        case SolverKind::LU:
        {
            d.backend.emplace<PermutedLU>().analyze(A);
            break;
        }
        case SolverKind::Auto:  // with CHOLMOD: its analysis picks
        case SolverKind::Cholmod:
        case SolverKind::CholmodSimplicial:
        {
#if LAPDEFORM_HAS_CHOLMOD
            Cholmod& cholmod = d.backend.emplace<Cholmod>(kind_, requested_ordering_);
            ordering_ = cholmod.analyze(A);
            kind_ = cholmod.supernodal() ? SolverKind::Cholmod : SolverKind::CholmodSimplicial;
#else
            assert(false && "the constructor refuses CHOLMOD kinds, and Auto is Cholesky here");
#endif
            break;
        }
    }
    d.n = A.rows();
}

void LinearSolver::factorize(const SparseMatrix& A)
{
    Impl& d = *impl_;
    assert(A.rows() == d.n && "analyze() first, with the same pattern");
    d.factorized = false;
    if (auto* ldlt = std::get_if<EigenCholesky>(&d.backend))
    {
        ldlt->factorize(A);
        if (ldlt->info() != Eigen::Success)
            throw SolverError("LinearSolver::factorize: " + describe(ldlt->info()));
        // LDLᵀ succeeds on indefinite matrices; positive pivots are what positive definite means.
        // The first non-positive pivot, named by its column in A (D is in the AMD order).
        const Eigen::VectorXd& D = ldlt->vectorD();
        for (Eigen::Index k = 0; k < D.size(); ++k)
            if (!(D(k) > 0.0))
            {
                const long column = ldlt->permutationPinv().indices()(k);
                throw SolverError("LinearSolver::factorize: the matrix is not positive definite "
                                  "(column " + std::to_string(column) + " has pivot " +
                                  std::to_string(D(k)) + ")",
                                  column);
            }
    }
    else if (auto* lu = std::get_if<PermutedLU>(&d.backend))
    {
        lu->factorize(A);
        if (lu->info() != Eigen::Success)
            throw SolverError("LinearSolver::factorize: " + describe(lu->info()));
    }
#if LAPDEFORM_HAS_CHOLMOD
    else if (auto* cholmod = std::get_if<Cholmod>(&d.backend))
        cholmod->factorize(A);
#endif
    d.factorized = true;
}

void LinearSolver::compute(const SparseMatrix& A)
{
    analyze(A);
    factorize(A);
}

Eigen::MatrixXd LinearSolver::solve(const Eigen::MatrixXd& B) const
{
    Impl& d = *impl_;
    if (!d.factorized)
        throw SolverError("LinearSolver::solve: nothing is factored (factorize() failed or was "
                          "not called)");
    assert(B.rows() == d.n);
    Eigen::MatrixXd X;
    if (const auto* ldlt = std::get_if<EigenCholesky>(&d.backend))
    {
        X = ldlt->solve(B);
        if (ldlt->info() != Eigen::Success)
            throw SolverError("LinearSolver::solve: " + describe(ldlt->info()));
    }
    else if (const auto* lu = std::get_if<PermutedLU>(&d.backend))
    {
        X = lu->solve(B);
    }
#if LAPDEFORM_HAS_CHOLMOD
    else if (auto* cholmod = std::get_if<Cholmod>(&d.backend))
        cholmod->solve(B, X);
#endif
    if (!X.allFinite())
        throw SolverError("LinearSolver::solve: the solution is not finite (the system is singular)");
    return X;
}

double LinearSolver::factor_nonzeros() const
{
    const Impl& d = *impl_;
    if (!d.factorized)
        return 0.0;
    if (const auto* ldlt = std::get_if<EigenCholesky>(&d.backend))
        return static_cast<double>(ldlt->matrixL().nestedExpression().nonZeros());
    if (const auto* lu = std::get_if<PermutedLU>(&d.backend))
        return lu->factor_nonzeros();
#if LAPDEFORM_HAS_CHOLMOD
    if (const auto* cholmod = std::get_if<Cholmod>(&d.backend))
        return cholmod->factor_nonzeros();
#endif
    return 0.0;
}

Eigen::MatrixXd solve_once(const SparseMatrix& A, const Eigen::MatrixXd& B, SolverKind kind)
{
    LinearSolver solver(kind);
    solver.compute(A);
    return solver.solve(B);
}

}  // namespace lapdeform
