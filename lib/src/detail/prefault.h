#pragma once
// Faulting in a large, freshly allocated block on a second thread while the caller fills it.
//
// A process's first write to a page costs a page fault. On virtual machines the fault is far
// dearer than the write: on this project's machine a first write to fresh memory runs at
// 0.35 GB/s with 4 KiB pages and at 0.4–1 GB/s with transparent huge pages, and two threads
// faulting in parallel take half the time of one (README, Benchmarks). A sparse factor of a few
// hundred thousand vertices is a gigabyte that its factorisation writes once, front to back, so
// its faults are a large share of the setup.

#include <pthread.h>

#include <atomic>
#include <cstddef>

namespace lapdeform::detail {

/// While alive, a thread of its own faults the pages of [data, data + bytes) in, from the end
/// towards the start, a chunk at a time, with madvise(MADV_POPULATE_WRITE): that maps pages
/// without writing them, so whatever the caller writes meanwhile stays as written, and a page the
/// caller has touched already costs nothing. The destructor stops the thread between chunks and
/// joins it: destroy this before the block is freed.
///
/// The thread has a small stack, blocks every signal and allocates nothing, so it leaves no
/// thread stack or malloc arena behind in the address space. Where it cannot be started, or on
/// kernels older than 5.14 (no MADV_POPULATE_WRITE), the caller's own writes fault the pages in,
/// as they would without this.
class BackgroundPrefault
{
  public:
    /// Blocks smaller than this are left to the caller. Faulting 8 MiB in costs 8–23 ms on this
    /// project's machine, starting and joining the thread 65 µs (median of 201).
    static constexpr std::size_t kMinBytes = std::size_t{8} << 20;

    /// Starts faulting [data, data + bytes) in; does nothing for blocks below kMinBytes.
    BackgroundPrefault(void* data, std::size_t bytes);
    ~BackgroundPrefault();
    BackgroundPrefault(const BackgroundPrefault&) = delete;
    BackgroundPrefault& operator=(const BackgroundPrefault&) = delete;

    /// Waits until every chunk is faulted in (or the kernel refused one).
    void wait();

  private:
    static void* run(void* self);

    char* begin_ = nullptr;  // the whole pages of the block
    char* end_ = nullptr;
    std::atomic<bool> stop_{false};
    pthread_t thread_{};
    bool running_ = false;  // a thread was started and not yet joined
};

}  // namespace lapdeform::detail
