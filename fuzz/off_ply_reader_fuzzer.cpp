// libFuzzer target: the OFF and PLY readers (ASCII and both binary byte orders). The first byte
// picks the format; the rest is the file.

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
    if (size < 1 || size > 64 * 1024)
        return -1;
    try
    {
        const char* extension = (data[0] & 1) ? ".ply" : ".off";
        const MeshFile file = read_mesh(fuzz::write_input(data + 1, size - 1, extension));
        if (validate_mesh(file).faces == 0)
            std::abort();
    }
    catch (const Error& e)
    {
        fuzz::check_one_line(e.what());
    }
    return 0;
}
