// The library's background page faulting (lib/src/detail/prefault.h), which the CHOLMOD back
// ends use for the values of a large factor.
#include "detail/prefault.h"

#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <vector>

namespace lapdeform::detail {
namespace {

// A fresh anonymous mapping, unmapped on destruction.
class Mapping
{
  public:
    explicit Mapping(std::size_t bytes) : bytes_(bytes)
    {
        void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        data_ = p == MAP_FAILED ? nullptr : static_cast<unsigned char*>(p);
    }
    ~Mapping()
    {
        if (data_ != nullptr)
            munmap(data_, bytes_);
    }
    Mapping(const Mapping&) = delete;
    Mapping& operator=(const Mapping&) = delete;

    unsigned char* data() const { return data_; }
    std::size_t bytes() const { return bytes_; }

    // Pages of the mapping that are in memory (mincore).
    std::size_t resident_pages() const
    {
        const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
        std::vector<unsigned char> in((bytes_ + page - 1) / page);
        if (mincore(data_, bytes_, in.data()) != 0)
            return 0;
        std::size_t n = 0;
        for (unsigned char flags : in)
            n += flags & 1u;
        return n;
    }
    std::size_t pages() const { return bytes_ / static_cast<std::size_t>(sysconf(_SC_PAGESIZE)); }

  private:
    std::size_t bytes_;
    unsigned char* data_ = nullptr;
};

constexpr std::size_t kLarge = 3 * BackgroundPrefault::kMinBytes + 12345;  // not a page multiple

bool populate_supported()
{
    Mapping probe(static_cast<std::size_t>(sysconf(_SC_PAGESIZE)));
    return madvise(probe.data(), probe.bytes(), MADV_POPULATE_WRITE) == 0;
}

TEST(BackgroundPrefault, FaultsEveryWholePageInAndKeepsWhatWasWritten)
{
    if (!populate_supported())
        GTEST_SKIP() << "this kernel has no MADV_POPULATE_WRITE (Linux < 5.14)";
    Mapping block(kLarge);
    ASSERT_NE(block.data(), nullptr);
    // What a caller writes before and while the pages are faulted in stays as it was written.
    const std::size_t mid = kLarge / 2;
    std::memset(block.data(), 0xA5, 4096);
    std::memset(block.data() + mid, 0x5A, 100);
    EXPECT_LT(block.resident_pages(), block.pages() / 2);
    BackgroundPrefault prefault(block.data() + 1, kLarge - 1);  // an unaligned start too
    prefault.wait();
    // The last partial page is the caller's (madvise takes whole pages).
    EXPECT_EQ(block.resident_pages(), block.pages());
    for (std::size_t i = 0; i < 4096; ++i)
        ASSERT_EQ(block.data()[i], 0xA5) << i;
    for (std::size_t i = mid; i < mid + 100; ++i)
        ASSERT_EQ(block.data()[i], 0x5A) << i;
    for (std::size_t i = 4096; i < mid; i += 4093)
        ASSERT_EQ(block.data()[i], 0) << i;
}

TEST(BackgroundPrefault, LeavesSmallBlocksToTheCaller)
{
    Mapping block(BackgroundPrefault::kMinBytes - 4096);
    ASSERT_NE(block.data(), nullptr);
    BackgroundPrefault prefault(block.data(), block.bytes());
    prefault.wait();
    EXPECT_EQ(block.resident_pages(), 0u);
}

TEST(BackgroundPrefault, StopsWhenDestroyedEarly)
{
    // Destroyed at once, it stops between chunks and joins: the block can be freed after it.
    for (int round = 0; round < 3; ++round)
    {
        Mapping block(kLarge);
        ASSERT_NE(block.data(), nullptr);
        {
            const BackgroundPrefault prefault(block.data(), block.bytes());
        }
        block.data()[0] = 1;  // still the caller's, and mapped
        EXPECT_EQ(block.data()[0], 1);
    }
}

}  // namespace
}  // namespace lapdeform::detail
