#include "cholmod_factor.h"

#include "address_space.h"
#include "huge_pages.h"

#include <lapdeform/errors.h>

#include <suitesparse/cholmod.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

// Two functions of the OpenMP runtime's C API, from libgomp, which CHOLMOD runs on. Declared
// here rather than through <omp.h>, which is the compiler's own (clang's is for its libomp).
extern "C" int omp_get_max_active_levels(void);
extern "C" void omp_set_max_active_levels(int max_levels);

namespace lapdeform::detail {

namespace {

using Long = SuiteSparse_long;

// CHOLMOD's two interfaces: 32-bit indices (cholmod_*) and 64-bit ones (cholmod_l_*), the same
// calls on the same structs. A factor starts with 32-bit indices, which its solves read in a
// third less memory traffic than 64-bit ones, and moves to 64-bit where the analysis finds it
// too large for them (more than 2³¹ entries), so no factor outgrows its indices.
struct Interface
{
    int itype;
    std::size_t index_bytes;
    int (*start)(cholmod_common*);
    int (*finish)(cholmod_common*);
    cholmod_factor* (*analyze)(cholmod_sparse*, cholmod_common*);
    int (*factorize)(cholmod_sparse*, cholmod_factor*, cholmod_common*);
    int (*free_factor)(cholmod_factor**, cholmod_common*);
    cholmod_factor* (*copy_factor)(cholmod_factor*, cholmod_common*);
    int (*change_factor)(int, int, int, int, int, cholmod_factor*, cholmod_common*);
    int (*solve2)(int, cholmod_factor*, cholmod_dense*, cholmod_sparse*, cholmod_dense**,
                  cholmod_sparse**, cholmod_dense**, cholmod_dense**, cholmod_common*);
    int (*free_dense)(cholmod_dense**, cholmod_common*);
};

constexpr Interface kNarrow{CHOLMOD_INT, sizeof(int), &cholmod_start, &cholmod_finish,
                            &cholmod_analyze, &cholmod_factorize, &cholmod_free_factor,
                            &cholmod_copy_factor, &cholmod_change_factor, &cholmod_solve2,
                            &cholmod_free_dense};
constexpr Interface kWide{CHOLMOD_LONG, sizeof(Long), &cholmod_l_start, &cholmod_l_finish,
                          &cholmod_l_analyze, &cholmod_l_factorize, &cholmod_l_free_factor,
                          &cholmod_l_copy_factor, &cholmod_l_change_factor, &cholmod_l_solve2,
                          &cholmod_l_free_dense};

// Entry k of a factor's index array (p, Perm) in the interface's width.
long index_at(const void* array, std::size_t k, const Interface& api)
{
    return api.itype == CHOLMOD_LONG ? static_cast<long>(static_cast<const Long*>(array)[k])
                                     : static_cast<long>(static_cast<const int*>(array)[k]);
}

// A's pattern in 64 bits, for the 64-bit interface.
struct LongPattern
{
    std::vector<Long> start;  // n + 1 column starts
    std::vector<Long> row;    // nnz(A) row indices

    explicit LongPattern(const Eigen::SparseMatrix<double>& A)
        : start(A.outerIndexPtr(), A.outerIndexPtr() + A.cols() + 1),
          row(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros())
    {
    }
};

// A view of A as CHOLMOD's symmetric matrix of its lower triangle (no copy of the values;
// CHOLMOD reads only): its own 32-bit pattern, or the 64-bit copy where one is given.
cholmod_sparse view_lower(const Eigen::SparseMatrix<double>& A, const LongPattern* wide)
{
    assert(wide == nullptr || wide->row.size() == static_cast<std::size_t>(A.nonZeros()));
    cholmod_sparse s{};
    s.nrow = static_cast<std::size_t>(A.rows());
    s.ncol = static_cast<std::size_t>(A.cols());
    s.nzmax = static_cast<std::size_t>(A.nonZeros());
    if (wide != nullptr)
    {
        s.p = const_cast<Long*>(wide->start.data());
        s.i = const_cast<Long*>(wide->row.data());
        s.itype = CHOLMOD_LONG;
    }
    else
    {
        s.p = const_cast<int*>(A.outerIndexPtr());
        s.i = const_cast<int*>(A.innerIndexPtr());
        s.itype = CHOLMOD_INT;
    }
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = -1;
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
    throw SolverError(std::string(call) + " failed in CHOLMOD (status " + std::to_string(status) + ")");
}

// One symbolic analysis of `a` with one CHOLMOD ordering; `c` then holds its flop count and
// non-zeros. \return nullptr where the factor is too large for the interface's indices
cholmod_factor* analyze_with(cholmod_sparse& a, int ordering, cholmod_common& c, const Interface& api)
{
    c.method[0].ordering = ordering;
    cholmod_factor* factor = api.analyze(&a, &c);
    if (factor == nullptr || c.status < CHOLMOD_OK)
    {
        api.free_factor(&factor, &c);
        if (c.status == CHOLMOD_TOO_LARGE)
            return nullptr;
        fail("the Cholesky analysis", c.status);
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

// SuiteSparse's large allocations (a large factor's values, its update matrices) are advised
// huge pages (huge_pages.h): the supernodal factorisation's dense kernels sweep these blocks, and
// on 4 KiB pages their faults and TLB misses cost a large share of it (docs/vgl.md measures it).

// The allocator SuiteSparse had before ours, which ours calls.
struct Allocator
{
    void* (*malloc)(std::size_t);
    void* (*calloc)(std::size_t, std::size_t);
    void* (*realloc)(void*, std::size_t);
};
Allocator previous{};

void* advised_malloc(std::size_t bytes)
{
    void* block = previous.malloc(bytes);
    advise_huge_pages(block, bytes);
    return block;
}

void* advised_calloc(std::size_t count, std::size_t size)
{
    void* block = previous.calloc(count, size);
    if (size != 0 && count <= SIZE_MAX / size)
        advise_huge_pages(block, count * size);
    return block;
}

void* advised_realloc(void* old, std::size_t bytes)
{
    void* block = previous.realloc(old, bytes);
    advise_huge_pages(block, bytes);
    return block;
}

// Routes SuiteSparse's allocations through the advising ones, once per process and before the
// library's first CHOLMOD call; an allocator installed before (by the program) stays the one
// that allocates.
void advise_suitesparse_allocations()
{
    static std::once_flag installed;
    std::call_once(installed, [] {
        previous = {SuiteSparse_config.malloc_func, SuiteSparse_config.calloc_func,
                    SuiteSparse_config.realloc_func};
        SuiteSparse_config.malloc_func = advised_malloc;
        SuiteSparse_config.calloc_func = advised_calloc;
        SuiteSparse_config.realloc_func = advised_realloc;
    });
}

// The room an unpacked simplicial factor gets beyond the analysis's count, from CHOLMOD's
// defaults (cholmod_common's grow0 = 1.2 times its columns' room, each grow1 = 1.2 times its
// count plus grow2 = 5 entries): 1.44·nnz(L) + 6n.
constexpr double kSimplicialGrowth = 1.44;
constexpr double kSimplicialColumnRoom = 6.0;

}  // namespace

// Takes, once per thread, what OpenBLAS keeps (above), so that no factorisation can make it
// hang: it checks that the address space holds the buffer and then factors a tridiagonal matrix
// of kReserveOrder, which makes OpenBLAS take it.
// \throw std::bad_alloc when the address space cannot hold it
void reserve_blas_buffer()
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
    advise_suitesparse_allocations();
    cholmod_common c{};
    cholmod_start(&c);
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.print = 0;
    cholmod_sparse a = view_lower(A, nullptr);
    cholmod_factor* factor = cholmod_analyze(&a, &c);
    if (factor != nullptr)
        cholmod_factorize(&a, factor, &c);
    const int status = c.status;
    cholmod_free_factor(&factor, &c);
    cholmod_finish(&c);
    if (status < CHOLMOD_OK)
        fail("the Cholesky factorisation", status);
    reserved = true;
}

namespace {

// The bytes a numeric factorisation of `L` (symbolic, of a matrix with `entries` stored
// non-zeros) allocates: L's values and row indices and, for a supernodal factor, its largest
// update matrix; and the permuted copies of A's lower triangle and its transpose that
// cholmod_factorize makes first.
double factorization_bytes(const cholmod_factor& L, double lnz, double entries, std::size_t index_bytes)
{
    const double entry = static_cast<double>(sizeof(double) + index_bytes);
    double bytes = entry * entries;
    if (L.is_super)
        bytes += sizeof(double) * (static_cast<double>(L.xsize) + static_cast<double>(L.maxcsize)) +
                 static_cast<double>(index_bytes) * static_cast<double>(L.ssize);
    else  // room to grow, as cholmod_change_factor gives an unpacked simplicial factor
        bytes += entry * (kSimplicialGrowth * lnz + kSimplicialColumnRoom * static_cast<double>(L.n));
    return bytes;
}

// Memory for a message: MiB below a GiB, GiB with a decimal above.
std::string memory(double bytes)
{
    constexpr double kMiB = 1 << 20, kGiB = 1 << 30;
    char text[32];
    if (bytes < kGiB)
        std::snprintf(text, sizeof text, "%.0f MiB", bytes / kMiB);
    else
        std::snprintf(text, sizeof text, "%.1f GiB", bytes / kGiB);
    return text;
}

}  // namespace

struct CholmodFactor::State
{
    const Interface* api = &kNarrow;
    cholmod_common common{};
    std::optional<LongPattern> pattern;  // A's in 64 bits, from the last analysis (64-bit only)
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
    double lnz = 0.0;    // non-zeros of L as the analysis counts them (no amalgamation zeros)
    double bytes = 0.0;  // what the numeric factorisation allocates, as the analysis estimates it

    explicit State(SolverKind kind) : supernodal_(kind == SolverKind::Cholmod             ? CHOLMOD_SUPERNODAL
                                                  : kind == SolverKind::CholmodSimplicial ? CHOLMOD_SIMPLICIAL
                                                                                          : CHOLMOD_AUTO)
    {
        start();
    }
    ~State()
    {
        release();
        api->finish(&common);
    }
    State(const State&) = delete;
    State& operator=(const State&) = delete;

    void release_workspace()
    {
        api->free_dense(&x, &common);
        api->free_dense(&y, &common);
        api->free_dense(&e, &common);
    }
    void release()
    {
        release_workspace();
        api->free_factor(&solve_factor, &common);
        api->free_factor(&factor, &common);
        pattern.reset();
        lnz = bytes = 0.0;
    }
    // Releases everything and starts over with the interface.
    void use(const Interface& next)
    {
        release();
        if (api == &next)
            return;
        api->finish(&common);
        api = &next;
        start();
    }

  private:
    void start()
    {
        advise_suitesparse_allocations();
        common = cholmod_common{};
        api->start(&common);
        common.supernodal = supernodal_;
        common.supernodal_switch = kSupernodalFlopsPerEntry;  // CHOLMOD_AUTO: fl / lnz against it
        // A supernodal factor is LLᵀ and stays supernodal (final_asis); a simplicial one is LDLᵀ:
        // no square roots.
        common.final_ll = 0;
        common.nmethods = 1;  // one ordering per cholmod_analyze; `analyze` chooses between them
        common.postorder = 1;
        common.print = 0;  // failures are reported by status and thrown, never printed
    }

    int supernodal_;
};

CholmodFactor::CholmodFactor(SolverKind kind, Ordering ordering, bool wide_indices)
    : simplicial_solves_(kind == SolverKind::Auto), wide_indices_(wide_indices), ordering_(ordering),
      state_(std::make_unique<State>(kind))
{
    assert(kind == SolverKind::Auto || kind == SolverKind::Cholmod || kind == SolverKind::CholmodSimplicial);
}

CholmodFactor::~CholmodFactor() = default;

Ordering CholmodFactor::analyze(const Eigen::SparseMatrix<double>& A)
{
    const SerialOpenMP serial;
    State& s = *state_;
    s.use(wide_indices_ ? kWide : kNarrow);
    Ordering used = Ordering::AMD;
    for (;;)  // at most twice: 32-bit indices, then 64-bit where the factor outgrows them
    {
        if (s.api == &kWide)
            s.pattern.emplace(A);
        cholmod_sparse a = view_lower(A, s.pattern ? &*s.pattern : nullptr);
        used = ordering_ == Ordering::METIS ? Ordering::METIS : Ordering::AMD;
        s.factor = analyze_with(a, used == Ordering::METIS ? CHOLMOD_METIS : CHOLMOD_AMD, s.common, *s.api);
        if (s.factor == nullptr)
        {
            if (s.api == &kWide)
                fail("the Cholesky analysis", CHOLMOD_TOO_LARGE);
            s.use(kWide);
            continue;
        }
        s.lnz = s.common.lnz;
        // CHOLMOD's own default tries METIS from 500 flops per non-zero of L, which sends large
        // surfaces to METIS too, where its longer analysis does not pay (see kMetisFlopsPerEntry).
        if (ordering_ == Ordering::Auto &&
            s.common.fl > kMetisFlopsPerEntry * static_cast<double>(A.nonZeros()))
        {
            const double amd_flops = s.common.fl;
            cholmod_factor* nested = analyze_with(a, CHOLMOD_METIS, s.common, *s.api);
            if (nested != nullptr && s.common.fl < amd_flops)
            {
                std::swap(s.factor, nested);
                s.lnz = s.common.lnz;
                used = Ordering::METIS;
            }
            s.api->free_factor(&nested, &s.common);
        }
        break;
    }
    s.bytes = factorization_bytes(*s.factor, s.lnz, static_cast<double>(A.nonZeros()), s.api->index_bytes);
    // Refused here, before the factorisation would run for minutes into swap or fail halfway.
    const double available = static_cast<double>(available_memory());
    if (s.bytes > available)
    {
        const double bytes = s.bytes, lnz = s.lnz;
        s.release();
        throw TooLargeError("the Cholesky factor (" + std::to_string(static_cast<long long>(lnz)) +
                                " non-zeros) needs an estimated " + memory(bytes) + ", more than the " +
                                memory(available) + " of memory available",
                            {});
    }
    return used;
}

void CholmodFactor::factorize(const Eigen::SparseMatrix<double>& A)
{
    const SerialOpenMP serial;
    State& s = *state_;
    assert(s.factor != nullptr && "analyze() first");
    s.api->free_factor(&s.solve_factor, &s.common);  // of the last values
    s.solves = 0;
    if (s.factor->is_super)
        reserve_blas_buffer();
    cholmod_sparse a = view_lower(A, s.pattern ? &*s.pattern : nullptr);
    s.api->factorize(&a, s.factor, &s.common);
    // CHOLMOD's supernodal LLᵀ stops at a non-positive pivot; its simplicial LDLᵀ factors
    // indefinite matrices too, so its D is checked here: its diagonal leads each column of L.
    std::size_t minor = s.factor->minor;
    if (s.common.status == CHOLMOD_OK && !s.factor->is_super && !s.factor->is_ll)
    {
        const auto* x = static_cast<const double*>(s.factor->x);
        for (std::size_t j = 0; j < s.factor->n && minor == s.factor->n; ++j)
            if (!(x[index_at(s.factor->p, j, *s.api)] > 0.0))
                minor = j;
    }
    if (s.common.status == CHOLMOD_NOT_POSDEF || minor < s.factor->n)
    {
        // L's column `minor` is A's column Perm[minor] (CHOLMOD factors the permuted matrix).
        const long column = s.factor->Perm != nullptr ? index_at(s.factor->Perm, minor, *s.api)
                                                      : static_cast<long>(minor);
        throw SolverError("the matrix is not positive definite "
                          "(column " + std::to_string(column) + ")",
                          column);
    }
    if (s.common.status < CHOLMOD_OK)
        fail("the Cholesky factorisation", s.common.status);
}

void CholmodFactor::solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X)
{
    const SerialOpenMP serial;
    State& s = *state_;
    // A factor solved once (a one-shot solve, the matrix blend's basis) goes without the copy.
    if (simplicial_solves_ && s.solves < 2 && ++s.solves == 2 && s.factor->is_super &&
        s.factor->n < static_cast<std::size_t>(kSimplicialSolveMaxOrder))
    {
        s.solve_factor = s.api->copy_factor(s.factor, &s.common);
        if (s.solve_factor == nullptr ||
            !s.api->change_factor(CHOLMOD_REAL, 1, 0, 1, 1, s.solve_factor, &s.common))
        {
            s.api->free_factor(&s.solve_factor, &s.common);
            fail("the Cholesky solve", s.common.status);
        }
    }
    cholmod_factor* factor = s.solve_factor != nullptr ? s.solve_factor : s.factor;
    cholmod_dense b = view(B);
    if (!s.api->solve2(CHOLMOD_A, factor, &b, nullptr, &s.x, nullptr, &s.y, &s.e, &s.common))
        fail("the Cholesky solve", s.common.status);
    X = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(s.x->x), B.rows(), B.cols());
}

double CholmodFactor::factor_nonzeros() const
{
    return state_->factor != nullptr ? state_->lnz : 0.0;
}

double CholmodFactor::estimated_bytes() const { return state_->bytes; }

bool CholmodFactor::wide_indices() const { return state_->api == &kWide; }

bool CholmodFactor::supernodal() const
{
    return state_->factor != nullptr && state_->factor->is_super;
}

}  // namespace lapdeform::detail
