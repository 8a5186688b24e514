#include "prefault.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <system_error>

namespace lapdeform::detail {

namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;  // x86-64's PMD size
constexpr std::size_t kChunk = std::size_t{2} << 20;  // faulted per madvise; the stop's granularity

std::uintptr_t round_up(std::uintptr_t x, std::uintptr_t to) { return (x + to - 1) / to * to; }
std::uintptr_t round_down(std::uintptr_t x, std::uintptr_t to) { return x / to * to; }

}  // namespace

BackgroundPrefault::BackgroundPrefault(void* data, std::size_t bytes)
{
    if (data == nullptr || bytes < kMinBytes)
        return;
    const auto first = reinterpret_cast<std::uintptr_t>(data);
    const auto last = first + bytes;
    // madvise works on whole pages: the partial pages at either end stay with the caller.
    const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
    const std::uintptr_t begin = round_up(first, page);
    const std::uintptr_t end = round_down(last, page);
    const std::uintptr_t huge_begin = round_up(first, kHugePage);
    const std::uintptr_t huge_end = round_down(last, kHugePage);
    if (huge_begin < huge_end)
        madvise(reinterpret_cast<void*>(huge_begin), huge_end - huge_begin, MADV_HUGEPAGE);
    try
    {
        thread_ = std::thread(&BackgroundPrefault::run, this, reinterpret_cast<char*>(begin),
                              reinterpret_cast<char*>(end));
    }
    catch (const std::system_error&)
    {
        // No thread to be had (its stack does not fit a limited address space, or the process
        // has its quota of threads): the caller's own writes fault the pages in, as without this.
    }
}

BackgroundPrefault::~BackgroundPrefault()
{
    stop_.store(true, std::memory_order_relaxed);
    wait();
}

void BackgroundPrefault::wait()
{
    if (thread_.joinable())
        thread_.join();
}

void BackgroundPrefault::run(char* begin, char* end)
{
    // From the end, where a caller filling the block front to back arrives last.
    while (end > begin && !stop_.load(std::memory_order_relaxed))
    {
        char* from = end - begin > static_cast<std::ptrdiff_t>(kChunk) ? end - kChunk : begin;
        if (madvise(from, static_cast<std::size_t>(end - from), MADV_POPULATE_WRITE) != 0)
            return;  // an old kernel (EINVAL), or no memory left: the caller's own faults remain
        end = from;
    }
}

}  // namespace lapdeform::detail
