#pragma once
// Transparent huge pages for the library's large blocks. A block's first write faults its pages
// in one by one; on 4 KiB pages a large sparse matrix takes tens of thousands of faults, which
// cost more than the arithmetic that fills it (docs/vgl.md, "At scale", measures it). Where the
// kernel gives huge pages on request (its `madvise` mode, Debian's default), advising a fresh
// block before its first write makes each fault bring 2 MiB.

#include <Eigen/SparseCore>

#include <cstddef>

namespace lapdeform::detail {

/// Blocks of this many bytes or more are advised; smaller ones are left to the allocator.
inline constexpr std::size_t kAdvisedBytes = std::size_t{32} << 20;

/// Asks the kernel to back the whole 2 MiB pages inside [block, block + bytes) with transparent
/// huge pages. Advice only: no value, size or address changes; a block under kAdvisedBytes, a
/// null block or a kernel without huge pages leaves it without effect. It pays only before the
/// block's pages are first written.
void advise_huge_pages(void* block, std::size_t bytes);

/// Makes `m` a compressed rows × cols matrix with room for exactly `entries` non-zeros, whose
/// row indices and values are advised and not yet written. The caller fills the column starts
/// (all 0 until then, so that `m` counts no entry), the rows and the values.
void resize_advised(Eigen::SparseMatrix<double>& m, Eigen::Index rows, Eigen::Index cols,
                    Eigen::Index entries);

/// A copy of `m` (compressed) in advised storage: the same entries, bit for bit.
Eigen::SparseMatrix<double> advised_copy(const Eigen::SparseMatrix<double>& m);

}  // namespace lapdeform::detail
