#include "constrained_system.h"

#include "disjoint_sets.h"
#include "huge_pages.h"
#include "message.h"

#include <lapdeform/errors.h>

#include <algorithm>
#include <string>

namespace lapdeform::detail {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Whether every column of A (compressed, rows ascending) stores its diagonal entry.
bool stores_diagonal(const SparseMatrix& A)
{
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    for (int j = 0; j < static_cast<int>(A.cols()); ++j)
        if (!std::binary_search(inner + outer[j], inner + outer[j + 1], j))
            return false;
    return true;
}

}  // namespace

Blocks split_blocks(const SparseMatrix& KtK, const std::vector<int>& unknown_index,
                    const VertexIndices& unknowns, const VertexIndices& held)
{
    const auto u = static_cast<Eigen::Index>(unknowns.size());
    Blocks b;
    b.coupling.resize(u, static_cast<Eigen::Index>(held.size()));
    if (held.empty() && stores_diagonal(KtK))  // every point unknown (as with soft constraints)
    {
        advised_copy(KtK).swap(b.unknown);
        return b;
    }
    // Column j of a block is column columns[j] of KᵀK restricted to the unknown rows. The
    // renumbering keeps the rows' order (the unknowns ascend), so each column is written in
    // place, sorted, into compressed storage; the unknown block's diagonal is stored even
    // where KᵀK has none.
    auto fill = [&](SparseMatrix& block, const VertexIndices& columns, bool diagonal) {
        const auto cols = static_cast<Eigen::Index>(columns.size());
        std::vector<int> outer(static_cast<std::size_t>(cols) + 1, 0);
        for (Eigen::Index j = 0; j < cols; ++j)
        {
            int c = diagonal ? 1 : 0;
            for (SparseMatrix::InnerIterator it(KtK, columns[j]); it; ++it)
                c += unknown_index[it.row()] >= 0 && it.row() != columns[j];
            outer[j + 1] = outer[j] + c;
        }
        resize_advised(block, u, cols, outer[cols]);
        std::copy(outer.begin(), outer.end(), block.outerIndexPtr());
        auto* inner = block.innerIndexPtr();
        double* value = block.valuePtr();
        for (Eigen::Index j = 0; j < cols; ++j)
        {
            int k = outer[j];
            bool diagonal_due = diagonal;
            for (SparseMatrix::InnerIterator it(KtK, columns[j]); it; ++it)
            {
                const int i = unknown_index[it.row()];
                if (i < 0)
                    continue;
                if (diagonal_due && i >= j)
                {
                    diagonal_due = false;
                    inner[k] = static_cast<int>(j);
                    value[k++] = i == j ? it.value() : 0.0;
                    if (i == j)
                        continue;
                }
                inner[k] = i;
                value[k++] = it.value();
            }
            if (diagonal_due)
            {
                inner[k] = static_cast<int>(j);
                value[k++] = 0.0;
            }
        }
    };
    fill(b.unknown, unknowns, true);
    fill(b.coupling, held, false);
    return b;
}

// The rows are K's, not KᵀK's entries: the same parts, from a third as many entries.
void check_every_part_constrained(const SparseMatrix& K, const std::vector<char>& constrained)
{
    const int n = static_cast<int>(K.cols());
    DisjointSets parts(n);
    std::vector<int> row_point(static_cast<std::size_t>(K.rows()), -1);  // a point of each row
    for (int j = 0; j < K.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(K, j); it; ++it)
            if (it.value() != 0.0)
            {
                int& point = row_point[static_cast<std::size_t>(it.row())];
                if (point < 0)
                    point = j;
                else
                    parts.unite(point, j);
            }
    std::vector<char> part_constrained(n, 0);
    std::vector<int> size(n, 0);
    for (int i = 0; i < n; ++i)
    {
        part_constrained[parts.find(i)] |= constrained[i];
        ++size[parts.find(i)];
    }
    int free_parts = 0;
    int example = -1;
    for (int i = 0; i < n; ++i)
        if (parts.find(i) == i && !part_constrained[i])
        {
            if (example < 0)
                example = i;
            ++free_parts;
        }
    if (free_parts > 0)
        throw InvalidInput(std::to_string(free_parts) +
                           " connected part(s) of the mesh have no handle or fixed vertex (one of " +
                           std::to_string(size[example]) + " vertices contains vertex " +
                           std::to_string(example) + "); the system would be singular: "
                           "constrain every part");
}

std::string explain_failure(const SolverError& e, const VertexIndices& unknowns,
                            const LaplacianMatrix& laplacian, const DeformationOptions& options)
{
    std::string where;
    if (e.column() >= 0 && e.column() < static_cast<long>(unknowns.size()))
        where = " at vertex " + std::to_string(unknowns[static_cast<std::size_t>(e.column())]);
    std::string cause;
    if (laplacian.negative_weights > 0)
        cause = std::to_string(laplacian.negative_weights) +
                " negative cotangent weights can cancel into a null vector of L (clamp them, or "
                "use intrinsic Delaunay weights)";
    else if (laplacian.degenerate_triangles > 0)
        cause = std::to_string(laplacian.degenerate_triangles) +
                " degenerate triangles leave vertices weakly coupled (uniform weights do not)";
    else
        cause = "the system is too ill-conditioned for double precision (constraint weights " +
                shown(options.handle_weight) + " and " + shown(options.fixed_weight) +
                ", or coordinates of very different scales)";
    return "the system is not positive definite" + where +
           "; likely cause: " + cause + " [" + e.what() + "]";
}

std::vector<OptionChange> shrinking_changes(const DeformationOptions& options)
{
    std::vector<OptionChange> changes;
    if (options.constraints == ConstraintMode::Soft)
        changes.push_back({"constraints", "hard"});
    // The region and the shell's size are the user's to choose: no value is suggested.
    changes.push_back({"roi", ""});
    if (options.method == Method::Volumetric)
    {
        if (options.graph_energy == GraphEnergy::Laplacian)
            changes.push_back({"graph_energy", "edges"});
        changes.push_back({"graph.max_shell_vertices", ""});
    }
    return changes;
}

}  // namespace lapdeform::detail
