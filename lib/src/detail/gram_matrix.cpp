#include "gram_matrix.h"

#include "huge_pages.h"

#include <lapdeform/errors.h>

#include <algorithm>
#include <cassert>
#include <limits>
#include <string>
#include <vector>

namespace lapdeform::detail {

Eigen::SparseMatrix<double> gram_matrix(const Eigen::SparseMatrix<double>& K)
{
    assert(K.isCompressed());
    const Eigen::Index n = K.cols();
    // K's rows, each with its columns ascending: Eigen's conversion, a counting sort.
    const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = K;
    const int* row_start = rows.outerIndexPtr();
    const int* row_column = rows.innerIndexPtr();
    const double* row_value = rows.valuePtr();

    // The pattern's size: column j of KᵀK holds the columns of the rows that column j of K meets.
    std::vector<int> seen(static_cast<std::size_t>(n), -1);
    std::vector<Eigen::Index> count(static_cast<std::size_t>(n), 0);
    Eigen::Index entries = 0;
    for (Eigen::Index j = 0; j < n; ++j)
    {
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it)
            for (int e = row_start[it.row()]; e < row_start[it.row() + 1]; ++e)
                if (seen[row_column[e]] != j)
                {
                    seen[row_column[e]] = static_cast<int>(j);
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
            for (int e = row_start[it.row()]; e < row_start[it.row() + 1]; ++e)
            {
                const int l = row_column[e];
                const double product = row_value[e] * kj;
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
