// lapdeform: the command-line driver of the lapdeform library.

#include "commands.h"
#include "picture.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/edit_table.h>
#include <lapdeform/options/option_table.h>

#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace {

// Keeps freed memory in the process for the next factorisation. glibc returns blocks above its
// mmap threshold, and the heap's top beyond its trim threshold, to the kernel on free, so each
// setup of a session (bench, view) faulted its workspaces in afresh: on this project's 2-core
// VM, more than half of a small mesh's setup (docs/performance.md#memory-and-threads). Blocks over 64 MiB
// are still mapped and unmapped (a large factor is not kept twice). A program linking the
// library gets the same with GLIBC_TUNABLES=glibc.malloc.mmap_threshold=67108864:
// glibc.malloc.trim_threshold=268435456.
void keep_freed_memory()
{
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

// A message as the one line the driver promises. The library quotes what it was given through
// lapdeform::printable; CLI11's messages quote the command line as it is, and this catches them
// and any message that slipped through. Long enough never to cut a message of the library's.
std::string one_line(std::string_view message)
{
    return lapdeform::printable(message, 4096);
}

// "; did you mean '--weights'?" for a mistyped flag of the subcommand that was parsed.
std::string suggestion(const CLI::App& app)
{
    for (const CLI::App* command : app.get_subcommands())
    {
        std::vector<std::string> flags;
        for (const CLI::Option* option : command->get_options())
            for (const std::string& name : option->get_lnames())
                flags.push_back("--" + name);
        for (const std::string& word : command->remaining())
            if (word.rfind("--", 0) == 0)
                return lapdeform::options::did_you_mean(word.substr(0, word.find('=')), flags);
    }
    return "";
}

}  // namespace

int main(int argc, char** argv)
{
    keep_freed_memory();
    lapdeform::install_temporary_cleanup();
    CLI::App app{"lapdeform: large mesh deformation with Laplacian coordinates "
                 "(Zhou et al., SIGGRAPH 2005)",
                 "lapdeform"};
    app.require_subcommand(1);
    lapdeform::cli::add_deform_command(app);
    lapdeform::cli::add_curve_command(app);
    lapdeform::cli::add_compare_command(app);
    lapdeform::cli::add_field_command(app);
    lapdeform::cli::add_check_command(app);
    lapdeform::cli::add_bench_command(app);
    lapdeform::cli::add_batch_command(app);
    lapdeform::cli::add_generate_command(app);
    lapdeform::cli::add_graph_command(app);
    lapdeform::cli::add_render_command(app);
    lapdeform::cli::add_view_command(app);
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::CallForHelp& e)
    {
        return app.exit(e);
    }
    catch (const CLI::CallForAllHelp& e)
    {
        return app.exit(e);
    }
    catch (const CLI::ParseError& e)
    {
        // One line, as for every other error (CLI11's default adds a second one).
        std::cerr << "lapdeform: " << one_line(e.what()) << suggestion(app) << " (see lapdeform --help)\n";
        return 2;
    }
    catch (const lapdeform::TooLargeError& e)
    {
        using lapdeform::options::Naming;
        std::cerr << "lapdeform: " << one_line(lapdeform::options::too_large_message(e, Naming::Flag)) << '\n';
        return 1;
    }
    catch (const lapdeform::Error& e)
    {
        std::cerr << "lapdeform: " << one_line(e.what()) << '\n';
        return 1;
    }
    catch (const std::bad_alloc&)
    {
        std::cerr << "lapdeform: out of memory (a large factorisation shrinks with --constraints hard "
                     "or a --roi)\n";
        return 1;
    }
    catch (const lapdeform::cli::ExitStatus& e)
    {
        return e.code;  // a command's verdict, already printed (check: 4, not deformable)
    }
    catch (const std::exception& e)
    {
        std::cerr << "lapdeform: internal error: " << one_line(e.what()) << '\n';
        return 3;
    }
    return 0;
}
