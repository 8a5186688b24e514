// libFuzzer target: the OBJ reader (vertices, faces with every index form, g/o groups) and
// validation of whatever it accepts. Any exception other than lapdeform::Error is a bug.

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
        const MeshFile file = read_mesh(fuzz::write_input(data, size, ".obj"));
        const MeshReport report = validate_mesh(file);
        if (report.vertices != file.mesh.n_vertices() || report.faces == 0)
            std::abort();
        for (const auto& name : file.groups.names)
            (void)file.groups.vertices(file.mesh, name);
    }
    catch (const Error& e)
    {
        fuzz::check_one_line(e.what());
    }
    return 0;
}
