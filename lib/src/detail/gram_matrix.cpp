#include "gram_matrix.h"

#include "huge_pages.h"

#include <lapdeform/errors.h>

#include <algorithm>
#include <cassert>
#include <limits>
#include <string>
#include <memory>
#include <vector>

namespace lapdeform::detail {

namespace {

// K's rows: K in compressed row storage, each row's columns ascending.
struct Rows
{
    std::vector<int> start;            // m + 1
    std::unique_ptr<int[]> column;     // nnz(K)
    std::unique_ptr<double[]> value;   // nnz(K)

    explicit Rows(const Eigen::SparseMatrix<double>& K)
        : start(static_cast<std::size_t>(K.rows()) + 1, 0),
          column(advised_array<int>(static_cast<std::size_t>(K.nonZeros()))),
          value(advised_array<double>(static_cast<std::size_t>(K.nonZeros())))
    {
        const int* inner = K.innerIndexPtr();
        for (Eigen::Index e = 0; e < K.nonZeros(); ++e)
            ++start[static_cast<std::size_t>(inner[e]) + 1];
        for (std::size_t r = 1; r < start.size(); ++r)
            start[r] += start[r - 1];
        std::vector<int> next(start.begin(), start.end() - 1);
        for (Eigen::Index j = 0; j < K.outerSize(); ++j)  // columns ascending: each row sorted
            for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it)
            {
                const int at = next[static_cast<std::size_t>(it.row())]++;
                column[at] = static_cast<int>(j);
                value[at] = it.value();
            }
    }
};

}  // namespace

Eigen::SparseMatrix<double> gram_matrix(const Eigen::SparseMatrix<double>& K)
{
    assert(K.isCompressed());
    const Eigen::Index n = K.cols();
    const Rows rows(K);

    // The pattern's size: column j of KᵀK holds the columns of the rows that column j of K meets.
    std::vector<int> seen(static_cast<std::size_t>(n), -1);
    std::vector<Eigen::Index> count(static_cast<std::size_t>(n), 0);
    Eigen::Index entries = 0;
    for (Eigen::Index j = 0; j < n; ++j)
    {
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it)
            for (int e = rows.start[it.row()]; e < rows.start[it.row() + 1]; ++e)
                if (seen[rows.column[e]] != j)
                {
                    seen[rows.column[e]] = static_cast<int>(j);
                    ++count[j];
                }
        entries += count[j];
    }
    if (entries > std::numeric_limits<int>::max())
        throw TooLargeError("KᵀK's " + std::to_string(entries) + " entries outgrow 32-bit indices", {});

    Eigen::SparseMatrix<double> C;
    resize_advised(C, n, n, entries);
    int* start = C.outerIndexPtr();
    int* inner = C.innerIndexPtr();
    double* value = C.valuePtr();
    start[0] = 0;
    for (Eigen::Index j = 0; j < n; ++j)
        start[j + 1] = static_cast<int>(start[j] + count[j]);

    // Each column: its sums accumulated in a dense vector in ascending k, its rows gathered as
    // they are met, sorted, then its sums read off in that order.
    std::vector<double> sum(static_cast<std::size_t>(n));
    std::fill(seen.begin(), seen.end(), -1);
    for (Eigen::Index j = 0; j < n; ++j)
    {
        int* rows_of_j = inner + start[j];
        int found = 0;
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it)
        {
            const double kj = it.value();
            for (int e = rows.start[it.row()]; e < rows.start[it.row() + 1]; ++e)
            {
                const int l = rows.column[e];
                const double product = rows.value[e] * kj;
                if (seen[l] != j)  // the first product is the sum, as Eigen's (0 + −0 would be +0)
                {
                    seen[l] = static_cast<int>(j);
                    rows_of_j[found++] = l;
                    sum[l] = product;
                }
                else
                    sum[l] += product;
            }
        }
        std::sort(rows_of_j, rows_of_j + found);
        for (int e = 0; e < found; ++e)
            value[start[j] + e] = sum[rows_of_j[e]];
    }
    return C;
}

}  // namespace lapdeform::detail
