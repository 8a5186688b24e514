// The library's background page faulting (lib/src/detail/prefault.h), which the CHOLMOD back
// ends use for the values of a large factor.
#include "detail/prefault.h"

#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstring>
#include <thread>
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

    // Pages of [from, to) of the mapping that are in memory (mincore); from and to are pages.
    std::size_t resident_pages(std::size_t from, std::size_t to) const
    {
        const std::size_t page = page_size();
        std::vector<unsigned char> in(to - from);
        if (mincore(data_ + from * page, (to - from) * page, in.data()) != 0)
            return 0;
        std::size_t n = 0;
        for (unsigned char flags : in)
            n += flags & 1u;
        return n;
    }
    // The whole pages of the mapping.
    std::size_t pages() const { return bytes_ / page_size(); }

    static std::size_t page_size() { return static_cast<std::size_t>(sysconf(_SC_PAGESIZE)); }

  private:
    std::size_t bytes_;
    unsigned char* data_ = nullptr;
};

constexpr std::size_t kLarge = 3 * BackgroundPrefault::kMinBytes + 12345;  // not a page multiple

bool populate_supported()
{
    Mapping probe(Mapping::page_size());
    return madvise(probe.data(), probe.bytes(), MADV_POPULATE_WRITE) == 0;
}

TEST(BackgroundPrefault, FaultsEveryWholePageInAndKeepsWhatIsWritten)
{
    if (!populate_supported())
        GTEST_SKIP() << "this kernel has no MADV_POPULATE_WRITE (Linux < 5.14)";
    Mapping block(kLarge);
    ASSERT_NE(block.data(), nullptr);
    // Written before the thread starts, and front to back while it runs, as a factorisation does.
    std::memset(block.data(), 0xA5, 4096);
    EXPECT_LT(block.resident_pages(0, block.pages()), block.pages() / 2);
    const std::size_t filled = kLarge / 2;
    {
        BackgroundPrefault prefault(block.data() + 1, kLarge - 1);  // an unaligned start too
        for (std::size_t i = 4096; i < filled; ++i)
            block.data()[i] = static_cast<unsigned char>(i % 251);
        prefault.wait();
        // Every whole page of the block, the one the start lies in aside (madvise takes whole
        // pages; the partial last page is outside pages()).
        EXPECT_EQ(block.resident_pages(1, block.pages()), block.pages() - 1);
    }
    for (std::size_t i = 0; i < 4096; ++i)
        ASSERT_EQ(block.data()[i], 0xA5) << i;
    for (std::size_t i = 4096; i < filled; ++i)
        ASSERT_EQ(block.data()[i], static_cast<unsigned char>(i % 251)) << i;
    for (std::size_t i = filled; i < kLarge; ++i)
        ASSERT_EQ(block.data()[i], 0) << i;
}

TEST(BackgroundPrefault, LeavesSmallBlocksToTheCaller)
{
    Mapping block(BackgroundPrefault::kMinBytes - Mapping::page_size());
    ASSERT_NE(block.data(), nullptr);
    BackgroundPrefault prefault(block.data(), block.bytes());
    prefault.wait();
    EXPECT_EQ(block.resident_pages(0, block.pages()), 0u);
}

TEST(BackgroundPrefault, StopsBeforeItsDestructorReturns)
{
    if (!populate_supported())
        GTEST_SKIP() << "this kernel has no MADV_POPULATE_WRITE (Linux < 5.14)";
    // Destroyed at once, it has stopped and joined its thread by the time the destructor
    // returns: a fresh mapping put at the block's place then stays untouched.
    for (int round = 0; round < 3; ++round)
    {
        Mapping block(kLarge);
        ASSERT_NE(block.data(), nullptr);
        {
            const BackgroundPrefault prefault(block.data(), block.bytes());
        }
        ASSERT_EQ(munmap(block.data(), block.bytes()), 0);
        void* fresh = mmap(block.data(), block.bytes(), PROT_READ | PROT_WRITE,
                           MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
        ASSERT_EQ(fresh, static_cast<void*>(block.data()));
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        EXPECT_EQ(block.resident_pages(0, block.pages()), 0u) << "round " << round;
    }
}

}  // namespace
}  // namespace lapdeform::detail
