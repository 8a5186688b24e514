#include "cholmod_factor.h"

#include "address_space.h"
#include "prefault.h"

#include <lapdeform/errors.h>

#include <suitesparse/cholmod.h>

#include <cassert>
#include <cstddef>
#include <new>
#include <optional>
#include <string>
#include <utility>

// Two functions of the OpenMP runtime's C API, from libgomp, which CHOLMOD runs on. Declared
// here rather than through <omp.h>, which is the compiler's own (clang's is for its libomp).
extern "C" int omp_get_max_active_levels(void);
extern "C" void omp_set_max_active_levels(int max_levels);

namespace lapdeform::detail {

namespace {

// A view of A as CHOLMOD's symmetric matrix of its lower triangle (no copy; CHOLMOD reads only).
cholmod_sparse view_lower(const Eigen::SparseMatrix<double>& A)
{
    cholmod_sparse s{};
    s.nrow = static_cast<std::size_t>(A.rows());
    s.ncol = static_cast<std::size_t>(A.cols());
    s.nzmax = static_cast<std::size_t>(A.nonZeros());
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = -1;
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
}

cholmod_dense view(const Eigen::MatrixXd& B)
{
    cholmod_dense d{};
    d.nrow = static_cast<std::size_t>(B.rows());
    d.ncol = static_cast<std::size_t>(B.cols());
    d.nzmax = d.nrow * d.ncol;
    d.d = d.nrow;
    d.x = const_cast<double*>(B.data());
    d.xtype = CHOLMOD_REAL;
    d.dtype = CHOLMOD_DOUBLE;
    return d;
}

// A failed CHOLMOD call: out of memory is std::bad_alloc, as in Eigen's back ends (no numerical
// failure to explain), anything else a SolverError naming the call and the status.
[[noreturn]] void fail(const char* call, int status)
{
    if (status == CHOLMOD_OUT_OF_MEMORY)
        throw std::bad_alloc();
    throw SolverError(std::string(call) + ": CHOLMOD failed (status " + std::to_string(status) + ")");
}

// One symbolic analysis of `a` with one CHOLMOD ordering; `c` then holds its flop count and
// non-zeros.
cholmod_factor* analyze_with(cholmod_sparse& a, int ordering, cholmod_common& c)
{
    c.method[0].ordering = ordering;
    cholmod_factor* factor = cholmod_analyze(&a, &c);
    if (factor == nullptr || c.status < CHOLMOD_OK)
    {
        cholmod_free_factor(&factor, &c);
        fail("LinearSolver::analyze", c.status);
    }
    return factor;
}

// CHOLMOD's supernodal factorisation zeroes and assembles each large supernode in OpenMP loops
// that ask for CHOLMOD_OMP_NUM_THREADS = 4 threads, a constant of its build, whatever the
// machine; their waits cost more than their work shares out (README, Benchmarks). While a call
// into CHOLMOD runs, this guard sets the calling thread's max-active-levels-var to 0, which makes
// each parallel region it opens inactive: one thread. The setting is per thread from OpenMP 5.1
// (libgomp from GCC 11; Debian 12 has GCC 12's), and is restored on leaving. OpenBLAS's threads
// do the dense work and keep it where OpenBLAS has its own (the pthreads build, Debian's
// default); an OpenMP build of OpenBLAS would run on this thread alone too.
class SerialOpenMP
{
  public:
    SerialOpenMP() : levels_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
    ~SerialOpenMP() { omp_set_max_active_levels(levels_); }
    SerialOpenMP(const SerialOpenMP&) = delete;
    SerialOpenMP& operator=(const SerialOpenMP&) = delete;

  private:
    int levels_;
};

// What the first supernodal factorisation of a thread takes, and keeps, from OpenBLAS (0.3.21)
// as Debian 12 builds it: a 128 MiB buffer for each thread calling it (BUFFER_SIZE on x86_64,
// 32 << 22), whose mapping it retries forever when the address space cannot hold it (fixed
// upstream in 0.3.30 by exiting). CHOLMOD's OpenMP loops run on the calling thread (see
// `SerialOpenMP`), so libgomp starts no thread to reserve for.
constexpr std::size_t kOpenBlasBuffer = (std::size_t{128} << 20) + 2 * 4096;  // and malloc's header
constexpr int kReserveOrder = 256;  // small: any supernodal factorisation calls the BLAS

// Takes, once per thread, what OpenBLAS keeps (above), so that no factorisation can make it
// hang: it checks that the address space holds the buffer and then factors a tridiagonal matrix
// of kReserveOrder, which makes OpenBLAS take it.
// \throw std::bad_alloc when the address space cannot hold it
void reserve_runtime_memory()
{
    thread_local bool reserved = false;
    if (reserved)
        return;
    require_address_space(kOpenBlasBuffer);

    Eigen::SparseMatrix<double> A(kReserveOrder, kReserveOrder);  // its lower triangle suffices
    A.reserve(Eigen::VectorXi::Constant(kReserveOrder, 2));
    for (int j = 0; j < kReserveOrder; ++j)
    {
        A.insert(j, j) = 2.0;
        if (j + 1 < kReserveOrder)
            A.insert(j + 1, j) = -1.0;
    }
    A.makeCompressed();
    cholmod_common c{};
    cholmod_start(&c);
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.print = 0;
    cholmod_sparse a = view_lower(A);
    cholmod_factor* factor = cholmod_analyze(&a, &c);
    if (factor != nullptr)
        cholmod_factorize(&a, factor, &c);
    const int status = c.status;
    cholmod_free_factor(&factor, &c);
    cholmod_finish(&c);
    if (status < CHOLMOD_OK)
        fail("LinearSolver::factorize", status);
    reserved = true;
}

}  // namespace

struct CholmodFactor::State
{
    cholmod_common common{};
    cholmod_factor* factor = nullptr;
    // `Auto` only: a simplicial copy of a small supernodal factor, made at the second solve after
    // a factorisation and used by it and the later ones (see kSimplicialSolveMaxOrder); the
    // supernodal factor stays for refactorisations.
    cholmod_factor* solve_factor = nullptr;
    int solves = 0;  // since the last factorisation, counted up to 2
    // Workspace of cholmod_solve2, kept so a pose allocates nothing (first-touch page faults
    // cost more than the solve's arithmetic on large meshes).
    cholmod_dense* x = nullptr;
    cholmod_dense* y = nullptr;
    cholmod_dense* e = nullptr;
    double lnz = 0.0;  // non-zeros of L as the analysis counts them (no amalgamation zeros)

    State() { cholmod_start(&common); }
    ~State()
    {
        release_workspace();
        cholmod_free_factor(&solve_factor, &common);
        cholmod_free_factor(&factor, &common);
        cholmod_finish(&common);
    }
    void release_workspace()
    {
        cholmod_free_dense(&x, &common);
        cholmod_free_dense(&y, &common);
        cholmod_free_dense(&e, &common);
    }
};

CholmodFactor::CholmodFactor(SolverKind kind, Ordering ordering)
    : simplicial_solves_(kind == SolverKind::Auto), ordering_(ordering), state_(std::make_unique<State>())
{
    assert(kind == SolverKind::Auto || kind == SolverKind::Cholmod || kind == SolverKind::CholmodSimplicial);
    cholmod_common& c = state_->common;
    c.supernodal = kind == SolverKind::Cholmod             ? CHOLMOD_SUPERNODAL
                   : kind == SolverKind::CholmodSimplicial ? CHOLMOD_SIMPLICIAL
                                                           : CHOLMOD_AUTO;
    c.supernodal_switch = kSupernodalFlopsPerEntry;  // CHOLMOD_AUTO: fl / lnz against it
    // A supernodal factor is LLᵀ and stays supernodal (final_asis); a simplicial one is LDLᵀ: no
    // square roots.
    c.final_ll = 0;
    c.nmethods = 1;  // one ordering per cholmod_analyze; `analyze` chooses between them
    c.postorder = 1;
    c.print = 0;  // failures are reported by status and thrown, never printed
}

CholmodFactor::~CholmodFactor() = default;

Ordering CholmodFactor::analyze(const Eigen::SparseMatrix<double>& A)
{
    const SerialOpenMP serial;
    State& s = *state_;
    s.release_workspace();
    cholmod_free_factor(&s.solve_factor, &s.common);
    cholmod_free_factor(&s.factor, &s.common);
    cholmod_sparse a = view_lower(A);
    Ordering used = ordering_ == Ordering::METIS ? Ordering::METIS : Ordering::AMD;
    s.factor = analyze_with(a, used == Ordering::METIS ? CHOLMOD_METIS : CHOLMOD_AMD, s.common);
    s.lnz = s.common.lnz;
    // CHOLMOD's own default tries METIS from 500 flops per non-zero of L, which sends large
    // surfaces to METIS too, where its longer analysis does not pay (see kMetisFlopsPerEntry).
    if (ordering_ == Ordering::Auto &&
        s.common.fl > kMetisFlopsPerEntry * static_cast<double>(A.nonZeros()))
    {
        const double amd_flops = s.common.fl;
        cholmod_factor* nested = analyze_with(a, CHOLMOD_METIS, s.common);
        if (s.common.fl < amd_flops)
        {
            std::swap(s.factor, nested);
            s.lnz = s.common.lnz;
            used = Ordering::METIS;
        }
        cholmod_free_factor(&nested, &s.common);
    }
    return used;
}

void CholmodFactor::factorize(const Eigen::SparseMatrix<double>& A)
{
    const SerialOpenMP serial;
    State& s = *state_;
    cholmod_free_factor(&s.solve_factor, &s.common);  // of the last values
    s.solves = 0;
    if (s.factor->is_super)
        reserve_runtime_memory();
    // The first factorisation after an analysis allocates L's values here rather than inside
    // cholmod_factorize (which would do the same, uninitialised, and zero each supernode as it
    // reaches it; the permuted copies of A that it makes first then live beside them as they
    // did), so that a second thread can fault them in from the far end meanwhile.
    std::optional<BackgroundPrefault> prefault;
    const bool allocated = s.factor->is_super && s.factor->xtype == CHOLMOD_PATTERN;
    if (allocated)
    {
        if (!cholmod_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, s.factor, &s.common))
            fail("LinearSolver::factorize", s.common.status);
        prefault.emplace(s.factor->x, s.factor->xsize * sizeof(double));
    }
    cholmod_sparse a = view_lower(A);
    cholmod_factorize(&a, s.factor, &s.common);
    prefault.reset();
    // Where CHOLMOD fails before it computes anything (its workspace out of memory), it returns
    // a factor it allocated to its symbolic form; so does this one, which leaves no values of
    // garbage to solve with.
    if (allocated && s.common.status < CHOLMOD_OK)
    {
        const int status = s.common.status;
        cholmod_change_factor(CHOLMOD_PATTERN, 1, 1, 1, 1, s.factor, &s.common);
        s.common.status = status;
    }
    // CHOLMOD's supernodal LLᵀ stops at a non-positive pivot; its simplicial LDLᵀ factors
    // indefinite matrices too, so its D is checked here: its diagonal leads each column of L.
    std::size_t minor = s.factor->minor;
    if (s.common.status == CHOLMOD_OK && !s.factor->is_super && !s.factor->is_ll)
    {
        const auto* p = static_cast<const int*>(s.factor->p);
        const auto* x = static_cast<const double*>(s.factor->x);
        for (std::size_t j = 0; j < s.factor->n && minor == s.factor->n; ++j)
            if (!(x[p[j]] > 0.0))
                minor = j;
    }
    if (s.common.status == CHOLMOD_NOT_POSDEF || minor < s.factor->n)
    {
        // L's column `minor` is A's column Perm[minor] (CHOLMOD factors the permuted matrix).
        const auto* perm = static_cast<const int*>(s.factor->Perm);
        const long column = perm != nullptr ? perm[minor] : static_cast<long>(minor);
        throw SolverError("LinearSolver::factorize: the matrix is not positive definite "
                          "(column " + std::to_string(column) + ")",
                          column);
    }
    if (s.common.status < CHOLMOD_OK)
        fail("LinearSolver::factorize", s.common.status);
}

void CholmodFactor::solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X)
{
    const SerialOpenMP serial;
    State& s = *state_;
    // A factor solved once (a one-shot solve, the matrix blend's basis) goes without the copy.
    if (simplicial_solves_ && s.solves < 2 && ++s.solves == 2 && s.factor->is_super &&
        s.factor->n < static_cast<std::size_t>(kSimplicialSolveMaxOrder))
    {
        s.solve_factor = cholmod_copy_factor(s.factor, &s.common);
        if (s.solve_factor == nullptr ||
            !cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, s.solve_factor, &s.common))
        {
            cholmod_free_factor(&s.solve_factor, &s.common);
            fail("LinearSolver::solve", s.common.status);
        }
    }
    cholmod_factor* factor = s.solve_factor != nullptr ? s.solve_factor : s.factor;
    cholmod_dense b = view(B);
    if (!cholmod_solve2(CHOLMOD_A, factor, &b, nullptr, &s.x, nullptr, &s.y, &s.e, &s.common))
        fail("LinearSolver::solve", s.common.status);
    X = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(s.x->x), B.rows(), B.cols());
}

double CholmodFactor::factor_nonzeros() const
{
    return state_->factor != nullptr ? state_->lnz : 0.0;
}

bool CholmodFactor::supernodal() const
{
    return state_->factor != nullptr && state_->factor->is_super;
}

}  // namespace lapdeform::detail
