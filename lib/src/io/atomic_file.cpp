#include "atomic_file.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <ostream>
#include <streambuf>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace lapdeform::io {
namespace {

namespace fs = std::filesystem;

std::string errno_message(int error)
{
    return error != 0 ? std::generic_category().message(error)
                      : std::string("the output stream failed");
}

// ---------------------------------------------------------------------------------------------
// The registry of this process's temporaries, for the signal handler
// ---------------------------------------------------------------------------------------------

// Fixed storage: a signal handler may neither allocate nor lock, only read memory and unlink().
// A temporary that finds no free slot (more than `slots` written at once) or whose path is
// longer than PATH_MAX is still written, only not removed on a signal.
constexpr int slots = 32;

enum SlotState : int
{
    Free,
    Busy,   // being filled or emptied: the handler leaves it alone
    Armed,  // holds the path of a temporary that exists or is about to
};

struct Slot
{
    std::atomic<int> state{Free};
    char path[PATH_MAX];
};

Slot registry[slots];

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots' states");

/// \return the slot holding `path`, −1 when none is free or `path` is too long.
int register_temporary(const std::string& path)
{
    if (path.size() >= PATH_MAX)
        return -1;
    for (int k = 0; k < slots; ++k)
    {
        int expected = Free;
        if (registry[k].state.compare_exchange_strong(expected, Busy))
        {
            std::memcpy(registry[k].path, path.c_str(), path.size() + 1);
            registry[k].state.store(Armed, std::memory_order_release);
            return k;
        }
    }
    return -1;
}

void unregister_temporary(int slot)
{
    if (slot < 0)
        return;
    registry[slot].state.store(Busy);
    registry[slot].state.store(Free, std::memory_order_release);
}

extern "C" void remove_temporaries_and_die(int signal)
{
    const int saved = errno;
    for (auto& slot : registry)
        if (slot.state.load(std::memory_order_acquire) == Armed)
            ::unlink(slot.path);
    errno = saved;
    // The handler was installed with SA_RESETHAND: the signal, blocked until the handler
    // returns, then takes its default action and ends the process with the usual status.
    std::raise(signal);
}

// ---------------------------------------------------------------------------------------------
// Temporary names
// ---------------------------------------------------------------------------------------------

constexpr const char* temporary_tag = ".lapdeform-";
constexpr const char* temporary_suffix = ".tmp";

// The target's name is cut here in the temporary's, so that the whole stays within NAME_MAX.
constexpr std::size_t kept_name_bytes = 200;

std::atomic<unsigned long> next_sequence{0};

fs::path temporary_path(const fs::path& target)
{
    std::string base = target.filename().string().substr(0, kept_name_bytes);
    return target.parent_path() /
           ("." + base + temporary_tag + std::to_string(::getpid()) + "-" +
            std::to_string(next_sequence.fetch_add(1)) + temporary_suffix);
}

bool is_alive(long pid)
{
    return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

/// Removes the temporaries in `dir` that processes no longer alive left behind. Best effort: a
/// directory that cannot be listed, or a file that cannot be removed, is left as it is.
void remove_stale_temporaries(const fs::path& dir)
{
    std::error_code ec;
    fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec);
    if (ec)
        return;
    const long self = static_cast<long>(::getpid());
    for (const fs::directory_iterator end; it != end; it.increment(ec))
    {
        if (ec)
            return;
        const long owner = temporary_owner(it->path().filename().string());
        if (owner > 0 && owner != self && !is_alive(owner))
        {
            std::error_code ignored;
            fs::remove(it->path(), ignored);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The file
// ---------------------------------------------------------------------------------------------

/// A stream buffer over a file descriptor that checks every write(2) and keeps the first
/// error's errno, so that the message says "File too large" or "No space left on device".
class FdBuffer : public std::streambuf
{
  public:
    explicit FdBuffer(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }

    int error() const { return error_; }

  protected:
    int_type overflow(int_type c) override
    {
        if (!drain())
            return traits_type::eof();
        if (!traits_type::eq_int_type(c, traits_type::eof()))
        {
            *pptr() = traits_type::to_char_type(c);
            pbump(1);
        }
        return traits_type::not_eof(c);
    }

    std::streamsize xsputn(const char* s, std::streamsize n) override
    {
        // Large blocks (the writers hand over 1 MiB) go straight to the file.
        if (n < static_cast<std::streamsize>(sizeof buffer_))
            return std::streambuf::xsputn(s, n);
        if (!drain() || !write_all(s, static_cast<std::size_t>(n)))
            return 0;
        return n;
    }

    int sync() override { return drain() ? 0 : -1; }

  private:
    bool drain()
    {
        const bool ok = write_all(pbase(), static_cast<std::size_t>(pptr() - pbase()));
        setp(buffer_, buffer_ + sizeof buffer_);
        return ok;
    }

    bool write_all(const char* p, std::size_t n)
    {
        if (error_ != 0)
            return false;
        while (n > 0)
        {
            const ssize_t written = ::write(fd_, p, n);
            if (written < 0)
            {
                if (errno == EINTR)
                    continue;
                error_ = errno;
                return false;
            }
            p += written;
            n -= static_cast<std::size_t>(written);
        }
        return true;
    }

    int fd_;
    int error_ = 0;
    char buffer_[1 << 16];
};

/// A new, empty file next to the target, registered for the signal handler. It is removed on
/// destruction unless it was renamed over the target, so no failure leaves a partial file.
class TempFile
{
  public:
    TempFile(const fs::path& target, const std::string& name) : name_(name)
    {
        for (int attempt = 0; attempt < 100; ++attempt)
        {
            path_ = temporary_path(target);
            slot_ = register_temporary(path_.string());
            fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
            if (fd_ >= 0)
                return;
            const int error = errno;
            unregister_temporary(slot_);
            slot_ = -1;
            if (error != EEXIST)
            {
                const fs::path dir =
                    target.parent_path().empty() ? fs::path(".") : target.parent_path();
                throw IoError(name_ + ": cannot write: cannot create a file in " + printable(dir.string()) +
                              ": " + errno_message(error));
            }
        }
        throw IoError(name_ + ": cannot write: cannot find a free temporary name");
    }

    ~TempFile()
    {
        if (fd_ >= 0)
            ::close(fd_);
        if (!committed_)
            ::unlink(path_.c_str());
        unregister_temporary(slot_);
    }

    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;

    int fd() const { return fd_; }

    /// Makes the written bytes durable and closes the file. \throw IoError on failure.
    void finish()
    {
        // A file system without fsync (EINVAL, ENOTSUP) has nothing more to make durable.
        if (::fsync(fd_) != 0 && errno != EINVAL && errno != ENOTSUP)
            fail(errno);
        const int fd = fd_;
        fd_ = -1;
        // After close, the descriptor is gone whatever it returns; EINTR loses nothing
        // once fsync has succeeded.
        if (::close(fd) != 0 && errno != EINTR)
            fail(errno);
    }

    void rename_to(const fs::path& target)
    {
        if (std::rename(path_.c_str(), target.c_str()) != 0)
            throw IoError(name_ + ": cannot write: cannot replace the file: " +
                          errno_message(errno));
        committed_ = true;
    }

    [[noreturn]] void fail(int error) const
    {
        throw IoError(name_ + ": cannot write: " + errno_message(error));
    }

  private:
    std::string name_;
    fs::path path_;
    int fd_ = -1;
    int slot_ = -1;
    bool committed_ = false;
};

}  // namespace

long temporary_owner(const std::string& filename)
{
    const std::size_t suffix_size = std::strlen(temporary_suffix);
    if (filename.size() < 2 || filename[0] != '.' || filename.size() <= suffix_size ||
        filename.compare(filename.size() - suffix_size, suffix_size, temporary_suffix) != 0)
        return 0;
    const std::size_t tag = filename.rfind(temporary_tag);
    if (tag == std::string::npos || tag < 2)
        return 0;
    // PID-N between the tag and the suffix, both decimal.
    const std::string digits = filename.substr(tag + std::strlen(temporary_tag),
                                               filename.size() - suffix_size - tag -
                                                   std::strlen(temporary_tag));
    const std::size_t dash = digits.find('-');
    if (dash == 0 || dash == std::string::npos || dash + 1 == digits.size() ||
        digits.find_first_not_of("0123456789-") != std::string::npos ||
        digits.find('-', dash + 1) != std::string::npos || dash > 9)
        return 0;
    return std::stol(digits.substr(0, dash));
}

void write_file_atomically(const fs::path& path, const std::string& name,
                           const std::function<void(std::ostream&)>& write)
{
    remove_stale_temporaries(path.parent_path());
    TempFile temp(path, name);
    FdBuffer buffer(temp.fd());
    std::ostream out(&buffer);
    write(out);
    out.flush();
    if (!out)
        temp.fail(buffer.error());
    temp.finish();
    temp.rename_to(path);
}

}  // namespace lapdeform::io

namespace lapdeform {

void install_temporary_cleanup()
{
    // Under a file-size limit the write then fails with EFBIG and its usual message, instead of
    // the signal ending the process with a temporary left behind.
    std::signal(SIGXFSZ, SIG_IGN);
    for (const int signal : {SIGINT, SIGTERM, SIGHUP})
    {
        struct sigaction previous = {};
        if (::sigaction(signal, nullptr, &previous) != 0 || previous.sa_handler == SIG_IGN)
            continue;  // ignored by whoever started us (nohup, a background job): keep it so
        struct sigaction action = {};
        action.sa_handler = io::remove_temporaries_and_die;
        sigemptyset(&action.sa_mask);
        action.sa_flags = SA_RESETHAND;
        ::sigaction(signal, &action, nullptr);
    }
}

}  // namespace lapdeform
