#pragma once
// A check, before an allocation that a library would not survive failing, that the address space
// (RLIMIT_AS, `ulimit -v`) can hold it.

#include <sys/mman.h>

#include <cstddef>
#include <new>

namespace lapdeform::detail {

/// Maps `bytes` of inaccessible memory, which RLIMIT_AS counts as it counts an allocation, and
/// unmaps it again.
/// \throw std::bad_alloc when the mapping fails
inline void require_address_space(std::size_t bytes)
{
    void* probe = mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (probe == MAP_FAILED)
        throw std::bad_alloc();
    munmap(probe, bytes);
}

}  // namespace lapdeform::detail
