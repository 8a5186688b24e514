// libFuzzer target: the STL reader, binary and ASCII (corner merging, counts, truncation),
// and validation of whatever it accepts. Any exception other than lapdeform::Error is a bug.

#include "fuzz_file.h"
#include "one_line.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/validation.h>

#include <cstdlib>

namespace {
lapdeform::fuzz::Cleanup cleanup;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace lapdeform;
    if (size > 64 * 1024)
        return -1;  // not kept in the corpus: the reader's cost is linear, nothing new is found
    try
    {
        const MeshFile file = read_mesh(fuzz::write_input(data, size, ".stl"));
        const MeshReport report = validate_mesh(file);
        if (report.vertices != file.mesh.n_vertices() || report.faces == 0)
            std::abort();
        // Every vertex of an STL is a corner of some triangle; a split copy is one too.
        for (const auto v : file.mesh.vertices())
            if (file.mesh.is_isolated(v) && static_cast<std::size_t>(v.idx()) >= file.file_vertices)
                std::abort();
    }
    catch (const Error& e)
    {
        fuzz::check_one_line(e.what());
    }
    return 0;
}
