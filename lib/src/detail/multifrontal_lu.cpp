#include "multifrontal_lu.h"

#include "sparse_symbolic.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <future>
#include <system_error>
#include <thread>
#include <utility>

namespace lapdeform::detail {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Index = Eigen::Index;
using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

// Fronts with at least this many columns update their parents through Eigen's matrix product.
constexpr Index kBlasWidth = 8;
// Two threads factor a matrix whose fronts' work (about their flops) is at least this much
// (about 1 ms of it), when a split into two halves and the fronts above them (less than
// `kSerialShare` of the work) is expected done in `kParallelTime` of one thread's time.
constexpr double kParallelWork = 3e6;
constexpr double kSerialShare = 0.5;
constexpr double kParallelTime = 0.8;
constexpr int kSplitSteps = 256;  // at most this many splits are tried (each sorts the candidates)

void MultifrontalLU::analyze(const SparseMatrix& A, int threads)
{
    assert(A.isCompressed() && A.rows() == A.cols());
    const int n = static_cast<int>(A.cols());
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const auto size = static_cast<std::size_t>(n);
    n_ = n;
    factored_ = false;

    // Fundamental supernodes: column j joins column j - 1's when it is j - 1's parent, j - 1 is
    // its only child, and its structure is j - 1's less j - 1 itself.
    const std::vector<int> parent = elimination_tree(A);
    const std::vector<int> count = column_counts(A, parent, postorder(parent));
    cholesky_nonzeros_ = 0.0;
    for (int c : count)
        cholesky_nonzeros_ += c;
    std::vector<int> children(size, 0);
    for (int j = 0; j < n; ++j)
        if (parent[j] != -1)
            ++children[parent[j]];
    std::vector<int> fundamental;
    for (int j = 0; j < n; ++j)
        if (j == 0 || parent[j - 1] != j || children[j] != 1 || count[j] != count[j - 1] - 1)
            fundamental.push_back(j);
    fundamental.push_back(n);

    // Relaxed supernodes (Ashcraft and Grimes 1989), with CHOLMOD's rule: a run of supernodes
    // joins the next one when that is its parent and the joined front, held dense, stays
    // narrow or mostly non-zero. Dense kernels then work on wider blocks.
    first_.clear();
    Index width = 0, true_entries = 0;  // the run's columns, and its non-zeros
    for (std::size_t t = 0; t + 1 < fundamental.size(); ++t)
    {
        const int f = fundamental[t];
        const Index w = fundamental[t + 1] - f, m = count[f];
        const Index own = w * m - w * (w - 1) / 2;
        if (!first_.empty() && parent[f - 1] == f)
        {
            const Index joined_width = width + w, joined_height = width + m;
            const Index joined = joined_width * joined_height - joined_width * (joined_width - 1) / 2;
            const double zeros = static_cast<double>(joined - true_entries - own) / static_cast<double>(joined);
            if (joined_width <= 4 || (joined_width <= 16 && zeros < 0.8) ||
                (joined_width <= 48 && zeros < 0.1) || zeros < 0.05)
            {
                width = joined_width;
                true_entries += own;
                continue;
            }
        }
        first_.push_back(f);
        width = w;
        true_entries = own;
    }
    const int supernodes = static_cast<int>(first_.size());
    first_.push_back(n);
    std::vector<int> supernode_of(size);
    for (int s = 0; s < supernodes; ++s)
        std::fill(supernode_of.begin() + first_[s], supernode_of.begin() + first_[s + 1], s);
    parent_.assign(static_cast<std::size_t>(supernodes), -1);
    for (int s = 0; s < supernodes; ++s)
        if (const int p = parent[first_[s + 1] - 1]; p != -1)
            parent_[s] = supernode_of[p];
    // The supernodes' children, as lists (a parent comes after its children).
    std::vector<int> child_begin(static_cast<std::size_t>(supernodes) + 1, 0);
    for (int s = 0; s < supernodes; ++s)
        if (parent_[s] != -1)
            ++child_begin[parent_[s] + 1];
    for (int s = 0; s < supernodes; ++s)
        child_begin[s + 1] += child_begin[s];
    std::vector<int> child(child_begin.back());
    {
        std::vector<int> next(child_begin.begin(), child_begin.end() - 1);
        for (int s = 0; s < supernodes; ++s)
            if (parent_[s] != -1)
                child[next[parent_[s]]++] = s;
    }

    // Each front's rows: its columns, then (ascending) the rows below them in A's columns and
    // in its children's fronts. Per child, the place of each of its rows below in this front.
    row_begin_.assign(static_cast<std::size_t>(supernodes) + 1, 0);
    rows_.clear();
    std::vector<int> mark(size, -1);
    std::vector<int> local(size);  // per row: its place in the front being built
    for (int s = 0; s < supernodes; ++s)
    {
        const int f = first_[s], l = first_[s + 1] - 1;
        const auto begin = rows_.size();
        for (int j = f; j <= l; ++j)
            rows_.push_back(j);
        for (int j = f; j <= l; ++j)
            for (int k = outer[j]; k < outer[j + 1]; ++k)
                if (const int i = inner[k]; i > l && mark[i] != s)
                {
                    mark[i] = s;
                    rows_.push_back(i);
                }
        for (int c = child_begin[s]; c < child_begin[s + 1]; ++c)
        {
            const int ch = child[c];
            for (int r = row_begin_[ch] + first_[ch + 1] - first_[ch]; r < row_begin_[ch + 1]; ++r)
                if (const int i = rows_[r]; i > l && mark[i] != s)
                {
                    mark[i] = s;
                    rows_.push_back(i);
                }
        }
        std::sort(rows_.begin() + static_cast<std::ptrdiff_t>(begin) + (l - f + 1), rows_.end());
        row_begin_[s + 1] = static_cast<int>(rows_.size());
    }
    // Relative indices, child by child in order (so per supernode, in `rows_`'s order).
    relative_.resize(rows_.size());
    for (int s = 0; s < supernodes; ++s)
    {
        for (int r = row_begin_[s]; r < row_begin_[s + 1]; ++r)
            local[rows_[r]] = r - row_begin_[s];
        for (int c = child_begin[s]; c < child_begin[s + 1]; ++c)
        {
            const int ch = child[c];
            for (int r = row_begin_[ch] + first_[ch + 1] - first_[ch]; r < row_begin_[ch + 1]; ++r)
                relative_[r] = local[rows_[r]];
        }
    }
    child_begin_ = std::move(child_begin);
    child_ = std::move(child);

    // Each supernode's values: L, m × w, then U above the front's other rows, w × (m − w).
    value_begin_.assign(static_cast<std::size_t>(supernodes) + 1, 0);
    for (int s = 0; s < supernodes; ++s)
    {
        const Index w = first_[s + 1] - first_[s], m = row_begin_[s + 1] - row_begin_[s];
        value_begin_[s + 1] = value_begin_[s] + w * (2 * m - w);
    }
    value_count_ = value_begin_.back();

    // Where A's entries go, grouped by supernode: (i, j) belongs to the front of the supernode
    // of min(i, j); to its L when j is one of its columns, to its U otherwise.
    assembly_begin_.assign(static_cast<std::size_t>(supernodes) + 1, 0);
    for (int j = 0; j < n; ++j)
        for (int k = outer[j]; k < outer[j + 1]; ++k)
            ++assembly_begin_[supernode_of[std::min(inner[k], j)] + 1];
    for (int s = 0; s < supernodes; ++s)
        assembly_begin_[s + 1] += assembly_begin_[s];
    const auto entries = static_cast<std::size_t>(A.nonZeros());
    assembly_source_.resize(entries);
    assembly_target_.resize(entries);
    std::vector<int> next(assembly_begin_.begin(), assembly_begin_.end() - 1);
    std::vector<int> cursor(static_cast<std::size_t>(supernodes));  // per supernode: in `rows_`
    for (int s = 0; s < supernodes; ++s)
        cursor[s] = row_begin_[s] + first_[s + 1] - first_[s];
    for (int s = 0; s < supernodes; ++s)
    {
        const int f = first_[s], l = first_[s + 1] - 1;
        const Index m = row_begin_[s + 1] - row_begin_[s];
        for (int r = row_begin_[s]; r < row_begin_[s + 1]; ++r)
            local[rows_[r]] = r - row_begin_[s];
        for (int j = f; j <= l; ++j)
            for (int k = outer[j]; k < outer[j + 1]; ++k)
            {
                const int i = inner[k];
                if (i >= f)  // in this front's L
                {
                    const int slot = next[s]++;
                    assembly_source_[slot] = k;
                    assembly_target_[slot] = value_begin_[s] + local[i] + m * (j - f);
                }
            }
        // Entries (i, j) of an earlier supernode t (i < f) lie in t's U: row i - f_t, and the
        // column of j's place among t's rows below. As j ascends those places do, so each
        // supernode keeps a cursor into its rows below.
        for (int j = f; j <= l; ++j)
            for (int k = outer[j]; k < outer[j + 1] && inner[k] < f; ++k)
            {
                const int i = inner[k], t = supernode_of[i];
                const int ft = first_[t];
                const Index wt = first_[t + 1] - ft, mt = row_begin_[t + 1] - row_begin_[t];
                int& at = cursor[t];
                while (rows_[at] < j)
                    ++at;
                assert(rows_[at] == j);
                const int slot = next[t]++;
                assembly_source_[slot] = k;
                assembly_target_[slot] =
                    value_begin_[t] + mt * wt + (i - ft) + wt * (at - row_begin_[t] - wt);
            }
    }

    split_for_two_threads(threads);
    pivot_row_.resize(size);
    values_.clear();
}

void MultifrontalLU::split_for_two_threads(int threads)
{
    // A front's work, about its flops: the panel, U's triangular solve and the update matrix,
    // plus the update's extend-add.
    const int supernodes = this->supernodes();
    std::vector<double> subtree(static_cast<std::size_t>(supernodes));
    double total = 0.0;
    for (int s = 0; s < supernodes; ++s)  // children first
    {
        const auto w = static_cast<double>(first_[s + 1] - first_[s]);
        const auto m = static_cast<double>(row_begin_[s + 1] - row_begin_[s]);
        const double own = 2.0 * w * (m - w) * (m - w) + 2.0 * w * w * m + (m - w) * (m - w);
        subtree[s] += own;
        total += own;
        if (parent_[s] != -1)
            subtree[parent_[s]] += subtree[s];
    }
    // Proportional mapping for two threads (after Pothen and Sun 1993): from the roots down,
    // the largest subtree gives way to its children, its front joining those factored after
    // both threads, and the subtrees are dealt to two halves (largest first, each to the
    // lighter half). Of the splits met until the fronts above reach `kSerialShare` of the
    // work, the one expected soonest done is kept, if it beats one thread by `kParallelTime`.
    part_.assign(static_cast<std::size_t>(supernodes), 0);
    parallel_ = false;
    if (threads < 2 || std::thread::hardware_concurrency() < 2 || total < kParallelWork)
        return;
    std::vector<int> candidates;
    for (int s = 0; s < supernodes; ++s)
        if (parent_[s] == -1)
            candidates.push_back(s);
    std::vector<int> above_halves;  // the fronts above the halves, in the order they got there
    double above = 0.0;             // their work
    double best = kParallelTime * total;
    std::size_t best_above = 0;
    std::vector<std::pair<int, char>> best_halves;
    const auto by_work = [&](int x, int y) { return subtree[x] > subtree[y]; };
    for (int step = 0; step < kSplitSteps && !candidates.empty() && above < kSerialShare * total;
         ++step)
    {
        // The fronts above only gain work and the larger half takes at least half the rest:
        // no later split can beat (total + above) / 2.
        if ((total + above) / 2.0 >= best)
            break;
        std::sort(candidates.begin(), candidates.end(), by_work);
        double halves[2] = {0.0, 0.0};
        std::vector<std::pair<int, char>> dealt;
        for (int c : candidates)
        {
            const int h = halves[1] < halves[0] ? 1 : 0;
            halves[h] += subtree[c];
            dealt.emplace_back(c, static_cast<char>(h));
        }
        if (const double time = above + std::max(halves[0], halves[1]); time < best)
        {
            best = time;
            best_above = above_halves.size();
            best_halves = std::move(dealt);
        }
        const int largest = candidates.front();
        candidates.erase(candidates.begin());
        above_halves.push_back(largest);
        above += subtree[largest];
        for (int c = child_begin_[largest]; c < child_begin_[largest + 1]; ++c)
        {
            candidates.push_back(child_[c]);
            above -= subtree[child_[c]];
        }
    }
    if (best_halves.empty())
        return;
    std::vector<char> placed(static_cast<std::size_t>(supernodes), 0);
    for (std::size_t k = 0; k < best_above; ++k)
    {
        part_[above_halves[k]] = kTop;
        placed[above_halves[k]] = 1;
    }
    for (const auto& [c, h] : best_halves)
    {
        part_[c] = h;
        placed[c] = 1;
    }
    for (int s = supernodes - 1; s >= 0; --s)  // parents first: the rest go with their parents
        if (!placed[s])
            part_[s] = part_[parent_[s]];
    parallel_ = true;
}

bool MultifrontalLU::factor_front(int s, const double* a, double threshold,
                                  std::vector<std::vector<double>>& update)
{
    const int f = first_[s];
    const Index w = first_[s + 1] - f, m = row_begin_[s + 1] - row_begin_[s], below = m - w;
    double* L = values_.data() + value_begin_[s];  // m × w
    double* U = L + m * w;                          // w × (m − w)
    std::fill(L, L + w * (2 * m - w), 0.0);
    for (int e = assembly_begin_[s]; e < assembly_begin_[s + 1]; ++e)
        values_[static_cast<std::size_t>(assembly_target_[e])] = a[assembly_source_[e]];
    std::vector<double>& C = update[s];  // (m − w) × (m − w)
    C.assign(static_cast<std::size_t>(below * below), 0.0);

    // Extend-add: each child's update matrix into this front, by the child's relative
    // indices (ascending, so the rows of this front's columns come first).
    for (int c = child_begin_[s]; c < child_begin_[s + 1]; ++c)
    {
        const int ch = child_[c];
        const Index wc = first_[ch + 1] - first_[ch];
        const Index mc = row_begin_[ch + 1] - row_begin_[ch] - wc;
        const int* rel = relative_.data() + row_begin_[ch] + wc;
        const Index split = std::lower_bound(rel, rel + mc, static_cast<int>(w)) - rel;
        const double* child_update = update[ch].data();
        for (Index q = 0; q < mc; ++q)
        {
            const double* from = child_update + mc * q;
            const Index column = rel[q];
            if (column < w)
            {
                double* to = L + m * column;
                for (Index r = 0; r < mc; ++r)
                    to[rel[r]] += from[r];
            }
            else
            {
                double* to_upper = U + w * (column - w);
                for (Index r = 0; r < split; ++r)
                    to_upper[rel[r]] += from[r];
                double* to_update = C.data() + below * (column - w) - w;
                for (Index r = split; r < mc; ++r)
                    to_update[rel[r]] += from[r];
            }
        }
        std::vector<double>().swap(update[ch]);
    }

    // The front's partial factorisation: its w columns, right-looking, pivots among its
    // first w rows.
    for (Index k = 0; k < w; ++k)
    {
        double* column = L + m * k;
        double largest = 0.0;
        for (Index r = k; r < m; ++r)
            if (const double a = std::abs(column[r]); !(a <= largest))  // NaN too
                largest = a;
        if (!(largest > 0.0) || !std::isfinite(largest))
            return false;
        Index pivot = k;
        if (!(std::abs(column[k]) >= threshold * largest) || column[k] == 0.0)
        {
            for (Index r = k + 1; r < w; ++r)
                if (std::abs(column[r]) > std::abs(column[pivot]))
                    pivot = r;
            if (!(std::abs(column[pivot]) >= threshold * largest) || column[pivot] == 0.0)
                return false;
            for (Index c = 0; c < w; ++c)
                std::swap(L[k + m * c], L[pivot + m * c]);
            for (Index c = 0; c < below; ++c)
                std::swap(U[k + w * c], U[pivot + w * c]);
            std::swap(pivot_row_[f + k], pivot_row_[f + pivot]);
        }
        const double inverse = 1.0 / column[k];
        for (Index r = k + 1; r < m; ++r)
            column[r] *= inverse;
        for (Index c = k + 1; c < w; ++c)
            if (const double u = L[k + m * c]; u != 0.0)
            {
                double* target = L + m * c;
                for (Index r = k + 1; r < m; ++r)
                    target[r] -= column[r] * u;
            }
    }
    if (below > 0)
    {
        const Block L11(L, w, w, Eigen::OuterStride<>(m));
        Block U12(U, w, below, Eigen::OuterStride<>(w));
        L11.triangularView<Eigen::UnitLower>().solveInPlace(U12);
        if (w >= kBlasWidth)
            Block(C.data(), below, below, Eigen::OuterStride<>(below)).noalias() -=
                Block(L + w, below, w, Eigen::OuterStride<>(m)) * U12;
        else  // a rank-w update column by column: Eigen's product packs its operands first
            for (Index q = 0; q < below; ++q)
            {
                double* target = C.data() + below * q;
                for (Index k = 0; k < w; ++k)
                    if (const double u = U[k + w * q]; u != 0.0)
                    {
                        const double* l = L + m * k + w;
                        for (Index r = 0; r < below; ++r)
                            target[r] -= l[r] * u;
                    }
            }
    }
    return true;
}

bool MultifrontalLU::factorize(const SparseMatrix& A, double threshold)
{
    try
    {
        if (factor_all(A, threshold))
        {
            off_diagonal_pivots_ = 0;
            for (int j = 0; j < n_; ++j)
                off_diagonal_pivots_ += pivot_row_[j] != j;
            factored_ = true;
            return true;
        }
    }
    catch (...)  // out of memory: the storage goes too
    {
        release();
        throw;
    }
    release();
    return false;
}

bool MultifrontalLU::factor_all(const SparseMatrix& A, double threshold)
{
    assert(A.cols() == n_ && A.nonZeros() == static_cast<Index>(assembly_source_.size()));
    factored_ = false;
    const int supernodes = this->supernodes();
    const double* a = A.valuePtr();
    values_.resize(static_cast<std::size_t>(value_count_));
    for (int j = 0; j < n_; ++j)
        pivot_row_[j] = j;
    // Each front's update matrix, from its factorisation to its parent's.
    std::vector<std::vector<double>> update(static_cast<std::size_t>(supernodes));
    std::atomic<bool> failed{false};  // a column without a pivot, or memory: both threads stop
    const auto factor_part = [&](char part) {
        try
        {
            for (int s = 0; s < supernodes && !failed.load(std::memory_order_relaxed); ++s)
                if (part_[s] == part && !factor_front(s, a, threshold, update))
                    failed = true;
        }
        catch (...)
        {
            failed = true;
            throw;
        }
    };
    {
        // The second half on a thread of its own, if one is to be had, beside the first; then
        // the fronts above both. The future joins before `update` goes.
        std::future<void> second;
        if (parallel_)
            try
            {
                second = std::async(std::launch::async, factor_part, char{1});
            }
            catch (const std::system_error&)
            {
            }
        factor_part(0);
        if (second.valid())
            second.get();
        else if (parallel_)
            factor_part(1);
    }
    if (!failed)
        factor_part(kTop);
    return !failed;
}

void MultifrontalLU::release()
{
    std::vector<double>().swap(values_);
    off_diagonal_pivots_ = 0;
    factored_ = false;
}

void MultifrontalLU::solve_in_place(Pass& X) const
{
    assert(factored_ && X.rows() == n_);
    const int supernodes = this->supernodes();
    using Row = Eigen::Matrix<double, 1, kPassColumns>;
    Index widest = 0;
    for (int s = 0; s < supernodes; ++s)
        widest = std::max<Index>(widest, first_[s + 1] - first_[s]);
    Pass gathered(widest, kPassColumns);  // a supernode's right-hand sides in pivot order
    for (int s = 0; s < supernodes; ++s)  // forward: P, then L (unit lower triangular)
    {
        const int f = first_[s];
        const Index w = first_[s + 1] - f, m = row_begin_[s + 1] - row_begin_[s];
        const int* rows = rows_.data() + row_begin_[s];
        const double* L = values_.data() + value_begin_[s];
        if (!std::equal(pivot_row_.begin() + f, pivot_row_.begin() + f + w, rows))
        {
            for (Index k = 0; k < w; ++k)
                gathered.row(k) = X.row(pivot_row_[f + k]);
            X.middleRows(f, w) = gathered.topRows(w);
        }
        for (Index k = 0; k < w; ++k)
        {
            const double* column = L + m * k;
            const Row x = X.row(f + k);
            for (Index r = k + 1; r < m; ++r)
                X.row(rows[r]) -= column[r] * x;
        }
    }
    for (int s = supernodes - 1; s >= 0; --s)  // backward: U
    {
        const int f = first_[s];
        const Index w = first_[s + 1] - f, m = row_begin_[s + 1] - row_begin_[s];
        const int* rows = rows_.data() + row_begin_[s];
        const double* L = values_.data() + value_begin_[s];
        const double* U = L + m * w;
        for (Index q = 0; q < m - w; ++q)
        {
            const Row x = X.row(rows[w + q]);
            for (Index k = 0; k < w; ++k)
                X.row(f + k) -= U[k + w * q] * x;
        }
        for (Index k = w - 1; k >= 0; --k)
        {
            const double* column = L + m * k;
            X.row(f + k) /= column[k];
            const Row x = X.row(f + k);
            for (Index r = 0; r < k; ++r)
                X.row(f + r) -= column[r] * x;
        }
    }
}

}  // namespace lapdeform::detail
