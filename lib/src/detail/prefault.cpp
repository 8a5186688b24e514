#include "prefault.h"

#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14; glibc's headers name it from 2.35
#endif

namespace lapdeform::detail {

namespace {

// Faulted in per madvise call, on 2 MiB boundaries (x86-64's huge page, where glibc's allocator
// asks for them): the stop's granularity, and how long each call holds the memory map's lock.
constexpr std::uintptr_t kChunk = std::uintptr_t{2} << 20;
// The thread's stack: it calls madvise and nothing else.
constexpr std::size_t kStack = std::size_t{256} << 10;

std::uintptr_t round_up(std::uintptr_t x, std::uintptr_t to) { return (x + to - 1) / to * to; }
std::uintptr_t round_down(std::uintptr_t x, std::uintptr_t to) { return x / to * to; }

}  // namespace

BackgroundPrefault::BackgroundPrefault(void* data, std::size_t bytes)
{
    if (data == nullptr || bytes < kMinBytes)
        return;
    // madvise works on whole pages: the partial pages at either end stay with the caller.
    const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
    const auto first = reinterpret_cast<std::uintptr_t>(data);
    begin_ = reinterpret_cast<char*>(round_up(first, page));
    end_ = reinterpret_cast<char*>(round_down(first + bytes, page));

    pthread_attr_t attributes;
    if (pthread_attr_init(&attributes) != 0)
        return;
    pthread_attr_setstacksize(&attributes,
                              std::max(kStack, static_cast<std::size_t>(PTHREAD_STACK_MIN)));
    // Signals are the application's threads' to take: the new thread inherits a full mask.
    sigset_t all, previous;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &previous);
    running_ = pthread_create(&thread_, &attributes, &BackgroundPrefault::run, this) == 0;
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    pthread_attr_destroy(&attributes);
}

BackgroundPrefault::~BackgroundPrefault()
{
    stop_.store(true, std::memory_order_relaxed);
    wait();
}

void BackgroundPrefault::wait()
{
    if (running_)
        pthread_join(thread_, nullptr);
    running_ = false;
}

void* BackgroundPrefault::run(void* self)
{
    auto& prefault = *static_cast<BackgroundPrefault*>(self);
    char* const begin = prefault.begin_;
    char* end = prefault.end_;
    // From the end, where a caller filling the block front to back arrives last.
    while (end > begin && !prefault.stop_.load(std::memory_order_relaxed))
    {
        const auto boundary = round_down(reinterpret_cast<std::uintptr_t>(end) - 1, kChunk);
        char* const from = std::max(begin, reinterpret_cast<char*>(boundary));
        if (madvise(from, static_cast<std::size_t>(end - from), MADV_POPULATE_WRITE) != 0)
            break;  // an old kernel (EINVAL), or no memory left (ENOMEM): the caller's faults remain
        end = from;
    }
    return nullptr;
}

}  // namespace lapdeform::detail
