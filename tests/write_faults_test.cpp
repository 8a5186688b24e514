// Writers under faults: a file-size limit cutting every format's output at several bytes, the
// signals that end a process during a write, and the temporaries a killed run leaves behind.
// Each case runs in a forked child, so that the limit and the signal stay there.

#include "temp_dir.h"
#include "driver_helpers.h"
#include "io/atomic_file.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using lapdeform::IoError;
using lapdeform::Mesh;

using Dir = lapdeform::test::TempDir;

std::string read_file(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& path, const std::string& text)
{
    std::ofstream(path, std::ios::binary) << text;
}

// The child's verdicts.
constexpr int threw_efbig = 10;
constexpr int wrote = 11;
constexpr int threw_other = 12;

/// Runs `body` in a forked child and returns its wait status.
int in_child(const std::function<int()>& body)
{
    const pid_t pid = ::fork();
    if (pid == 0)
    {
        int code = threw_other;
        try
        {
            code = body();
        }
        catch (...)
        {
        }
        ::_exit(code);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
}

/// In a child with the driver's signal set-up and a file-size limit of `limit` bytes, runs
/// `write`; the verdict says whether it threw the IoError of a file too large.
int write_under_limit(std::uint64_t limit, const std::function<void()>& write)
{
    return in_child(
        [&]
        {
            lapdeform::install_temporary_cleanup();
            const rlimit rl{limit, limit};
            if (::setrlimit(RLIMIT_FSIZE, &rl) != 0)
                return threw_other;
            try
            {
                write();
            }
            catch (const IoError& e)
            {
                return std::string(e.what()).find(": cannot write: File too large") !=
                               std::string::npos
                           ? threw_efbig
                           : threw_other;
            }
            return wrote;
        });
}

struct Writer
{
    std::string file;
    std::function<void(const fs::path&)> write;
};

std::vector<Writer> every_writer(const Mesh& mesh)
{
    lapdeform::VertexField field;
    for (std::size_t k = 0; k < mesh.n_vertices(); ++k)
        field.quality.push_back(0.5 * static_cast<double>(k));
    return {
        {"out.obj", [&mesh](const fs::path& p) { lapdeform::write_mesh(p, mesh); }},
        {"out.off", [&mesh](const fs::path& p) { lapdeform::write_mesh(p, mesh); }},
        {"out.ply", [&mesh](const fs::path& p) { lapdeform::write_mesh(p, mesh); }},
        {"out.stl", [&mesh](const fs::path& p) { lapdeform::write_mesh(p, mesh); }},
        {"field.ply", [&mesh, field](const fs::path& p)
         { lapdeform::write_mesh_with_field(p, mesh, field); }},
        // What the JSON report, the graph OBJ and PNG pictures are written through.
        {"report.json", [](const fs::path& p)
         {
             lapdeform::write_atomically(p, [](std::ostream& out)
                                         { out << std::string(100000, 'x'); });
         }},
    };
}

TEST(WriteFaults, EveryWriterFailsCleanlyWhereverTheLimitCutsIt)
{
    Dir dir;
    const Mesh mesh = lapdeform::make_icosphere(3);
    for (const Writer& writer : every_writer(mesh))
    {
        SCOPED_TRACE(writer.file);
        writer.write(dir / ("full_" + writer.file));
        const std::uint64_t full = fs::file_size(dir / ("full_" + writer.file));
        fs::remove(dir / ("full_" + writer.file));
        ASSERT_GT(full, 1000u);

        const fs::path target = dir / writer.file;
        const std::string before = "the previous result\n";
        // At the first byte, inside the header, mid-file, and one byte short of the end.
        for (const std::uint64_t limit : {std::uint64_t{0}, std::uint64_t{50}, full / 2, full - 1})
        {
            SCOPED_TRACE("limit " + std::to_string(limit));
            write_file(target, before);
            const int status = write_under_limit(limit, [&] { writer.write(target); });
            ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
            EXPECT_EQ(WEXITSTATUS(status), threw_efbig);
            EXPECT_EQ(read_file(target), before);
            EXPECT_EQ(dir.entries(), std::vector<std::string>{writer.file});
        }
        // At the full size the write succeeds: the limit is what failed above.
        const int status = write_under_limit(full, [&] { writer.write(target); });
        ASSERT_TRUE(WIFEXITED(status));
        EXPECT_EQ(WEXITSTATUS(status), wrote);
        EXPECT_EQ(fs::file_size(target), full);
        fs::remove(target);
    }
}

TEST(WriteFaults, SignalDuringAWriteRemovesTheTemporary)
{
    Dir dir;
    const fs::path target = dir / "out.obj";
    for (const int signal : {SIGINT, SIGTERM, SIGHUP})
    {
        SCOPED_TRACE("signal " + std::to_string(signal));
        write_file(target, "old\n");
        const int status = in_child(
            [&]
            {
                lapdeform::install_temporary_cleanup();
                lapdeform::write_atomically(target,
                                            [&](std::ostream& out)
                                            {
                                                out << std::string(200000, 'x');
                                                out.flush();
                                                std::raise(signal);
                                            });
                return wrote;
            });
        ASSERT_TRUE(WIFSIGNALED(status)) << "exited with " << WEXITSTATUS(status);
        EXPECT_EQ(WTERMSIG(status), signal);  // the default action, as without the handler
        EXPECT_EQ(read_file(target), "old\n");
        EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.obj"});
    }
}

pid_t dead_process()
{
    const pid_t pid = ::fork();
    if (pid == 0)
        ::_exit(0);
    ::waitpid(pid, nullptr, 0);
    return pid;
}

TEST(WriteFaults, StaleTemporariesOfDeadProcessesAreRemoved)
{
    Dir dir;
    const std::string dead = std::to_string(dead_process());
    const std::string alive = std::to_string(::getppid());
    const std::string self = std::to_string(::getpid());
    const std::vector<std::string> kept = {
        ".a.obj.lapdeform-" + alive + "-0.tmp",  // a live process's write in progress
        ".a.obj.lapdeform-" + self + "-3.tmp",   // this process's own (another thread's)
        ".a.obj.lapdeform-x-0.tmp",              // not the rule's name
        ".a.obj.tmp-0123456789abcdef.obj",
        "a.obj.lapdeform-" + dead + "-0.tmp",  // not hidden
        "a.obj",
    };
    for (const auto& name : kept)
        write_file(dir / name, "x");
    write_file(dir / (".a.obj.lapdeform-" + dead + "-0.tmp"), "stale");
    write_file(dir / (".b.ply.lapdeform-" + dead + "-12.tmp"), "stale");

    lapdeform::write_mesh(dir / "new.obj", lapdeform::make_icosphere(1));

    std::vector<std::string> expected = kept;
    expected.push_back("new.obj");
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(dir.entries(), expected);
}

TEST(WriteFaults, TemporaryNamesFollowTheRule)
{
    using lapdeform::io::temporary_owner;
    EXPECT_EQ(temporary_owner(".out.stl.lapdeform-4242-0.tmp"), 4242);
    EXPECT_EQ(temporary_owner(".a.b.lapdeform-1.lapdeform-77-15.tmp"), 77);
    EXPECT_EQ(temporary_owner("out.stl.lapdeform-4242-0.tmp"), 0);
    EXPECT_EQ(temporary_owner(".out.stl.lapdeform-4242.tmp"), 0);
    EXPECT_EQ(temporary_owner(".out.stl.lapdeform--0.tmp"), 0);
    EXPECT_EQ(temporary_owner(".out.stl.lapdeform-42-0-1.tmp"), 0);
    EXPECT_EQ(temporary_owner(".out.stl.lapdeform-99999999999-0.tmp"), 0);
    EXPECT_EQ(temporary_owner(".lapdeform-42-0.tmp"), 0);
}

TEST(WriteFaults, DriverUnderAFileSizeLimitSaysSoInOneLine)
{
    // No `trap '' XFSZ`: the driver ignores SIGXFSZ itself.
    Dir dir;
    write_file(dir / "c.stl", "previous result\n");
    const auto r = lapdeform::test::run_driver(dir / "", "generate creature -o c.stl --quiet",
                                               "ulimit -f 8 &&");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.stderr_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("c.stl: cannot write: File too large"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(dir / "c.stl"), "previous result\n");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.stl"});
}

}  // namespace
