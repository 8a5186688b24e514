#include "huge_pages.h"

#include <sys/mman.h>

#include <algorithm>
#include <cassert>
#include <cstdint>

namespace lapdeform::detail {

void advise_huge_pages(void* block, std::size_t bytes)
{
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t huge_page = std::uintptr_t{2} << 20;
    if (block == nullptr || bytes < kAdvisedBytes)
        return;
    const auto start = reinterpret_cast<std::uintptr_t>(block);
    const std::uintptr_t begin = (start + huge_page - 1) & ~(huge_page - 1);
    const std::uintptr_t end = (start + bytes) & ~(huge_page - 1);
    if (end > begin)
        madvise(reinterpret_cast<void*>(begin), end - begin,
                MADV_HUGEPAGE);  // advice: a refusal changes nothing
#else
    (void)block, (void)bytes;
#endif
}

void resize_advised(Eigen::SparseMatrix<double>& m, Eigen::Index rows, Eigen::Index cols,
                    Eigen::Index entries)
{
    Eigen::SparseMatrix<double>(rows, cols).swap(m);  // the old storage goes with the temporary
    m.resizeNonZeros(entries);
    advise_huge_pages(m.innerIndexPtr(), static_cast<std::size_t>(entries) * sizeof(int));
    advise_huge_pages(m.valuePtr(), static_cast<std::size_t>(entries) * sizeof(double));
}

Eigen::SparseMatrix<double> advised_copy(const Eigen::SparseMatrix<double>& m)
{
    assert(m.isCompressed());
    Eigen::SparseMatrix<double> copy;
    resize_advised(copy, m.rows(), m.cols(), m.nonZeros());
    std::copy_n(m.outerIndexPtr(), m.outerSize() + 1, copy.outerIndexPtr());
    std::copy_n(m.innerIndexPtr(), m.nonZeros(), copy.innerIndexPtr());
    std::copy_n(m.valuePtr(), m.nonZeros(), copy.valuePtr());
    return copy;
}

}  // namespace lapdeform::detail
