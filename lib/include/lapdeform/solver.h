#pragma once
/// \file solver.h
/// Sparse direct solvers behind one interface, split into symbolic analysis (depends on the
/// pattern), numeric factorisation (depends on the values) and solves (depend on the right-hand
/// side), so a deformation session pays each only when its input changes (METHOD.md §4).
///
/// Back ends: Eigen's SimplicialLDLT and lapdeform's multifrontal LU, with Eigen's SparseLU behind
/// it (always built), and CHOLMOD's simplicial and supernodal Cholesky when lapdeform is built
/// with SuiteSparse (CMake option LAPDEFORM_WITH_CHOLMOD, on when libsuitesparse-dev is found).
/// CHOLMOD's supernodal module is GPL-licensed: a lapdeform built with it is distributed under
/// the GPL's terms. CHOLMOD's own OpenMP loops run on the calling thread (faster, measured on 2
/// cores: README, Benchmarks); the BLAS keeps its threads. The LU factors two subtrees of its
/// elimination tree on two threads where its work is large enough (about a millisecond or more)
/// and the machine has two cores. While a supernodal factor of 8 MiB or more is computed for the
/// first time after an analysis, a thread of the library's maps its pages, so that the
/// factorisation finds them mapped (faster where page faults are dear, as on virtual machines).

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace lapdeform {

/// The factorisation a `LinearSolver` uses.
enum class SolverKind
{
    Auto,      ///< the fastest Cholesky available for the system: CHOLMOD supernodal where its
               ///< factorisation needs `kSupernodalFlopsPerEntry` flops per non-zero of L or
               ///< more (solving on a simplicial copy below `kSimplicialSolveMaxOrder`
               ///< unknowns), CHOLMOD simplicial otherwise; Eigen's SimplicialLDLT without
               ///< CHOLMOD. The default.
    Cholesky,  ///< Eigen SimplicialLDLT (AMD ordering): symmetric positive definite systems
    LU,        ///< LU of the AMD-permuted matrix with threshold partial pivoting (a diagonal
               ///< pivot stays unless below 1 % of its column's largest entry): lapdeform's
               ///< multifrontal LU, which pivots within supernodes, and Eigen SparseLU where a
               ///< column finds no pivot there. For systems with a symmetric pattern, positive
               ///< definite or not: the report's choice, and an independent cross-check of the
               ///< Cholesky back ends
    Cholmod,   ///< CHOLMOD supernodal LLᵀ (dense BLAS kernels on supernodes): large systems
    CholmodSimplicial,  ///< CHOLMOD simplicial LDLᵀ
};

/// The fill-reducing ordering of the CHOLMOD back ends (Eigen's always use AMD).
enum class Ordering
{
    Auto,   ///< AMD, and METIS as well where AMD's factorisation would cost more than
            ///< `kMetisFlopsPerEntry` flops per stored entry of A, keeping the ordering of
            ///< fewer flops: surfaces keep AMD, volumetric graphs get METIS. The default.
    AMD,    ///< approximate minimum degree: fast to compute
    METIS,  ///< METIS nested dissection: less fill and fewer flops on large meshes, but on
            ///< surfaces its analysis costs about as much as the factorisation saves
            ///< (armadillo 233k: 25 % fewer non-zeros in L, analysis 6× longer); on volumetric
            ///< graphs it saves far more (bunny 30k, VGL: 45 % fewer non-zeros, 73 % fewer flops)
};

/// From `Ordering::Auto`, METIS is tried when AMD's factorisation needs more flops than this
/// per stored entry of A (both triangles). METIS pays where the flops it saves outweigh its
/// longer analysis (about 0.6 µs per entry against 2·10¹⁰ flop/s when it saves half): at
/// about 2.5·10⁴. Surfaces stay below (LᵀL of the 477k-vertex bunny: 1.9·10⁴), volumetric
/// graphs of a few 10⁴ points exceed it (VGL of the 14k armadillo: 3.1·10⁴, of the 30k
/// bunny: 1.5·10⁵), while small ones stay with AMD, which METIS would not beat (tiger: 3·10³).
inline constexpr double kMetisFlopsPerEntry = 2.5e4;

/// From `Auto`, CHOLMOD factors supernodally where the analysis counts at least this many flops
/// per non-zero of L (CHOLMOD's `supernodal_switch`, 40 by its default): dense kernels on
/// supernodes pay where columns share long runs of rows. Setup with either factorisation forced
/// (simplicial against supernodal): tiger LᵀL, 69 flops per entry, 17.1 against 20.5 ms; a
/// 2.7k-vertex bar, 87, 8.8 against 7.2 ms; a 10k-vertex icosphere, 306, 198 against 44 ms.
inline constexpr double kSupernodalFlopsPerEntry = 80.0;

/// From `Auto`, a supernodal factor of a system below this order is copied into simplicial form
/// at its second solve, and that solve and the later ones use the copy: on small systems the
/// supernodal solve's dense calls per supernode cost more than the simplicial solve's index
/// reads. Solves of LᵀL + S (supernodal, copy, simplicial LDLᵀ): a 2.6k-vertex icosphere 0.48,
/// 0.35, 0.32 ms; the creature (5.8k) 0.90, 0.67, 0.61 ms; a 9.8k-vertex bar 2.00, 1.78,
/// 1.72 ms; a 10k-vertex icosphere 3.25, 3.67, 4.04 ms. The copy keeps the supernodes' padding
/// zeros, hence its 4–13 % over LDLᵀ. Making it costs one to three solves in memory the
/// process reuses, and its page faults in fresh memory (7–36 ms for those systems here).
inline constexpr Eigen::Index kSimplicialSolveMaxOrder = 10000;

/// Whether this build of lapdeform has the back end (`Cholmod` and `CholmodSimplicial` need
/// SuiteSparse; the others are always there).
bool solver_available(SolverKind kind);

/// A prefactored sparse symmetric linear system A·X = B.
///
///     LinearSolver solver(SolverKind::Auto);
///     solver.compute(A);        // analyze + factorize
///     X = solver.solve(B);      // as often as needed
///
/// The back end's types are hidden; copying is disabled, moving is cheap. One solver must not
/// be used from several threads at once (CHOLMOD keeps workspace between solves).
class LinearSolver
{
  public:
    /// \throw InvalidInput when this build lacks the back end (see `solver_available`) or the
    ///        ordering is METIS and the back end is Eigen's.
    explicit LinearSolver(SolverKind kind = SolverKind::Auto, Ordering ordering = Ordering::Auto);
    ~LinearSolver();
    LinearSolver(LinearSolver&&) noexcept;
    LinearSolver& operator=(LinearSolver&&) noexcept;
    LinearSolver(const LinearSolver&) = delete;
    LinearSolver& operator=(const LinearSolver&) = delete;

    /// Symbolic analysis (fill-reducing ordering, elimination tree) of A's pattern; `Auto`
    /// picks its back end here (see `SolverKind::Auto`).
    /// \pre A is square, compressed and symmetric (both triangles stored)
    /// \throw InvalidInput (the LU back end) when A's pattern is not symmetric
    void analyze(const Eigen::SparseMatrix<double>& A);

    /// Numeric factorisation of A, which must have the pattern last given to `analyze` and be
    /// compressed.
    /// \throw SolverError when the factorisation fails or, for the Cholesky back ends, A is not
    ///        positive definite (the message names the column: typically a part of the mesh
    ///        with no constraint, or weights that cancel).
    /// \throw std::bad_alloc when the factor does not fit in memory (every back end; likewise
    ///        from `analyze` and `solve`).
    void factorize(const Eigen::SparseMatrix<double>& A);

    /// `analyze(A)` then `factorize(A)`.
    void compute(const Eigen::SparseMatrix<double>& A);

    /// \param B  n × k right-hand sides (k = 3 for x, y, z)
    /// \return X with A·X = B
    /// \throw SolverError when nothing is factored (`factorize` failed or was not called), or
    ///        the solve fails or gives a non-finite value.
    Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

    /// \return the back end: the one given, or for `Auto` the one `analyze` picked (`Auto`
    ///         until an analysis succeeds; `Cholmod` also where the solves use a simplicial copy).
    SolverKind kind() const { return kind_; }

    /// \return the ordering: the one given, or for `Ordering::Auto` the one `analyze` picked
    ///         (AMD for Eigen's back ends).
    Ordering ordering() const { return ordering_; }

    /// \return the order n of the factored system, 0 before `analyze`.
    Eigen::Index size() const;

    /// \return the number of non-zeros of the factor (L, or L and U), 0 before `factorize`.
    double factor_nonzeros() const;

  private:
    struct Impl;
    SolverKind requested_;
    SolverKind kind_;
    Ordering requested_ordering_;
    Ordering ordering_;
    std::unique_ptr<Impl> impl_;
};

/// Solves A·X = B once.
/// \throw SolverError as `LinearSolver::factorize` and `LinearSolver::solve` do.
Eigen::MatrixXd solve_once(const Eigen::SparseMatrix<double>& A, const Eigen::MatrixXd& B,
                           SolverKind kind = SolverKind::Auto);

}  // namespace lapdeform
