#pragma once
// The memory a process can use: a check, before an allocation that a library would not survive
// failing, that the address space (RLIMIT_AS, `ulimit -v`) can hold it, the memory left for one
// large allocation, and what /proc/self/statm says is mapped and resident.

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <new>
#include <optional>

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

/// \return field `field` of /proc/self/statm in bytes (Linux: 0 the address space mapped, 1 the
///         resident set), or nothing where it cannot be read.
inline std::optional<std::size_t> statm_bytes(int field)
{
    std::FILE* statm = std::fopen("/proc/self/statm", "r");
    if (statm == nullptr)
        return std::nullopt;
    unsigned long pages = 0;
    bool read = true;
    for (int k = 0; k <= field && read; ++k)
        read = std::fscanf(statm, "%lu", &pages) == 1;
    std::fclose(statm);
    if (!read)
        return std::nullopt;
    return static_cast<std::size_t>(pages) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

/// \return the bytes of the process's address space mapped now (`statm_bytes(0)`), 0 where it
///         cannot be read.
inline std::size_t mapped_bytes() { return statm_bytes(0).value_or(0); }

/// \return the memory one more allocation can take: the machine's physical memory, or less
///         where the address-space limit (RLIMIT_AS) leaves less beside what is mapped now.
///         A figure for refusing work that cannot fit, not a promise (other processes share the
///         physical memory).
inline std::size_t available_memory()
{
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    std::size_t available = pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page)
                                                  : static_cast<std::size_t>(-1);
    rlimit limit{};
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    {
        const std::size_t cap = static_cast<std::size_t>(limit.rlim_cur);
        available = std::min(available, cap - std::min(cap, mapped_bytes()));
    }
    return available;
}

}  // namespace lapdeform::detail
