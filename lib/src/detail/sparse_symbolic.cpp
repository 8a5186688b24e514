#include "sparse_symbolic.h"

#include <lapdeform/errors.h>

#include <cstddef>
#include <string>

namespace lapdeform::detail {

using SparseMatrix = Eigen::SparseMatrix<double>;

std::vector<int> transpose_positions(const SparseMatrix& A)
{
    const int n = static_cast<int>(A.cols());
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    // As j ascends, the entries (i, j) met are the transposes of column i's entries in turn.
    std::vector<int> transposed(static_cast<std::size_t>(A.nonZeros()));
    std::vector<int> next(outer, outer + n);  // per column: its first entry not yet matched
    for (int j = 0; j < n; ++j)
        for (int k = outer[j]; k < outer[j + 1]; ++k)
        {
            const int i = inner[k];
            const int t = next[static_cast<std::size_t>(i)]++;
            if (t >= outer[i + 1] || inner[t] != j)
                throw InvalidInput("LinearSolver::analyze: the matrix's pattern is not symmetric "
                                   "(entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                   ") has no entry (" + std::to_string(j) + ", " +
                                   std::to_string(i) + "), or the rows are not sorted)");
            transposed[static_cast<std::size_t>(k)] = t;
        }
    return transposed;
}

void permute_symmetric_pattern(const SparseMatrix& A, const std::vector<int>& transposed,
                               const Permutation& P, const Permutation& P_inverse, SparseMatrix& PA,
                               std::vector<int>& source)
{
    // PA is filled row by row, each row r in one sweep of column P(r) of A (the pattern is
    // symmetric), so every column's rows ascend without a sort; the entry held, A(P(r), i) for
    // the entry (i, P(r)) swept, is its transpose. The values are left to the gather, which
    // the factorisation does anyway.
    const int n = static_cast<int>(A.cols());
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const int* old_of = P.indices().data();          // new → old
    const int* new_of = P_inverse.indices().data();  // old → new
    const auto entries = static_cast<std::size_t>(A.nonZeros());
    PA.resize(n, n);
    PA.resizeNonZeros(static_cast<Eigen::Index>(entries));
    int* permuted_outer = PA.outerIndexPtr();
    int* permuted_inner = PA.innerIndexPtr();
    permuted_outer[0] = 0;
    for (int c = 0; c < n; ++c)
        permuted_outer[c + 1] = permuted_outer[c] + outer[old_of[c] + 1] - outer[old_of[c]];
    std::vector<int> fill(permuted_outer, permuted_outer + n);  // per column of PA: its next slot
    source.resize(entries);
    for (int r = 0; r < n; ++r)
        for (int k = outer[old_of[r]]; k < outer[old_of[r] + 1]; ++k)
        {
            const int slot = fill[static_cast<std::size_t>(new_of[inner[k]])]++;
            permuted_inner[slot] = r;
            source[static_cast<std::size_t>(slot)] = transposed[static_cast<std::size_t>(k)];
        }
}

std::vector<int> elimination_tree(const SparseMatrix& A)
{
    const int n = static_cast<int>(A.cols());
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    // Liu's algorithm: each entry (i, k) above the diagonal climbs from i, with path compression
    // through `ancestor`, to the root of its subtree so far, which becomes a child of k.
    std::vector<int> parent(static_cast<std::size_t>(n), -1);
    std::vector<int> ancestor(static_cast<std::size_t>(n), -1);
    for (int k = 0; k < n; ++k)
        for (int p = outer[k]; p < outer[k + 1] && inner[p] < k; ++p)
            for (int i = inner[p], up = 0; i != -1 && i < k; i = up)
            {
                up = ancestor[i];
                ancestor[i] = k;
                if (up == -1)
                    parent[i] = k;
            }
    return parent;
}

std::vector<int> postorder(const std::vector<int>& parent)
{
    const int n = static_cast<int>(parent.size());
    const auto size = parent.size();
    // A depth-first search from each root through the lists of children, smallest child first.
    std::vector<int> child(size, -1);
    std::vector<int> sibling(size, -1);
    for (int j = n - 1; j >= 0; --j)
        if (parent[j] != -1)
        {
            sibling[j] = child[parent[j]];
            child[parent[j]] = j;
        }
    std::vector<int> post(size);
    std::vector<int> stack(size);
    int visited = 0;
    for (int root = 0; root < n; ++root)
        if (parent[root] == -1)
            for (int top = (stack[0] = root, 0); top >= 0;)
            {
                const int p = stack[top];
                if (child[p] == -1)
                {
                    --top;
                    post[visited++] = p;
                }
                else
                {
                    stack[++top] = child[p];
                    child[p] = sibling[child[p]];
                }
            }
    return post;
}

std::vector<int> column_counts(const SparseMatrix& A, const std::vector<int>& parent,
                               const std::vector<int>& post)
{
    const int n = static_cast<int>(A.cols());
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const auto size = static_cast<std::size_t>(n);
    // Column j of the factor holds the rows i whose row subtrees reach j. An entry (i, j) of the
    // lower triangle adds one where j is a leaf of row i's subtree, and takes one back at the
    // least common ancestor of j and that subtree's previous leaf; a leaf column starts at 1
    // (its diagonal) and each column takes one back for its parent. Summed up the tree, the
    // differences are the column counts.
    std::vector<int> count(size);
    std::vector<int> first(size, -1);  // per node: the postorder rank of its first descendant
    for (int q = 0; q < n; ++q)
    {
        int j = post[q];
        count[j] = first[j] == -1 ? 1 : 0;
        for (; j != -1 && first[j] == -1; j = parent[j])
            first[j] = q;
    }
    std::vector<int> max_first(size, -1);      // per row: the largest `first` of its leaves so far
    std::vector<int> previous_leaf(size, -1);  // per row: its subtree's last leaf so far
    std::vector<int> ancestor(size);           // per node: towards its root so far, compressed
    for (int i = 0; i < n; ++i)
        ancestor[i] = i;
    for (int q = 0; q < n; ++q)
    {
        const int j = post[q];
        if (parent[j] != -1)
            --count[parent[j]];
        for (int p = outer[j]; p < outer[j + 1]; ++p)
        {
            const int i = inner[p];
            if (i <= j || first[j] <= max_first[i])
                continue;  // not a leaf of row i's subtree
            max_first[i] = first[j];
            const int previous = previous_leaf[i];
            previous_leaf[i] = j;
            ++count[j];
            if (previous == -1)
                continue;
            int lca = previous;
            while (lca != ancestor[lca])
                lca = ancestor[lca];
            for (int s = previous, up = 0; s != lca; s = up)
            {
                up = ancestor[s];
                ancestor[s] = lca;
            }
            --count[lca];
        }
        if (parent[j] != -1)
            ancestor[j] = parent[j];
    }
    for (int j = 0; j < n; ++j)  // a parent comes after its children
        if (parent[j] != -1)
            count[parent[j]] += count[j];
    return count;
}

}  // namespace lapdeform::detail
