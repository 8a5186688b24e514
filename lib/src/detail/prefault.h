#pragma once
// Faulting in a large, freshly allocated block on a second thread while the caller fills it.
//
// A process's first write to a page costs a page fault. On virtual machines the fault is far
// dearer than the write: on this project's machine a first touch runs at 0.35 GB/s with 4 KiB
// pages and at 0.4–1 GB/s with transparent huge pages, whose memory the host has to back, and
// two threads faulting in parallel take half the time of one. A sparse factor of a few hundred
// thousand vertices is a gigabyte that its factorisation touches once, front to back, so its
// faults are a large share of the setup (README, Benchmarks).

#include <atomic>
#include <cstddef>
#include <thread>

namespace lapdeform::detail {

/// While alive, a thread of its own faults the pages of [data, data + bytes) in, from the end
/// towards the start, chunk by chunk, with madvise(MADV_POPULATE_WRITE): it maps the pages
/// without writing them, so whatever the caller has written stays as it is, and a page the
/// caller has touched already costs nothing. Before that thread starts, the block is marked for
/// transparent huge pages (madvise(MADV_HUGEPAGE), which "madvise" mode of
/// /sys/kernel/mm/transparent_hugepage/enabled needs and which is otherwise harmless).
/// The destructor stops the thread between chunks and joins it: destroy this before the block
/// is freed. On kernels older than 5.14 (no MADV_POPULATE_WRITE) the thread stops at once and
/// only the huge-page advice remains; where no thread can be started, there is only the advice.
class BackgroundPrefault
{
  public:
    /// Blocks smaller than this are left to the caller: their faults cost less than a thread.
    static constexpr std::size_t kMinBytes = std::size_t{8} << 20;

    /// Starts faulting [data, data + bytes) in; does nothing for blocks below kMinBytes.
    BackgroundPrefault(void* data, std::size_t bytes);
    ~BackgroundPrefault();
    BackgroundPrefault(const BackgroundPrefault&) = delete;
    BackgroundPrefault& operator=(const BackgroundPrefault&) = delete;

    /// Waits until every chunk is faulted in (or the kernel refused one); for tests.
    void wait();

  private:
    void run(char* begin, char* end);

    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace lapdeform::detail
