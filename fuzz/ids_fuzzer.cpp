// libFuzzer target: the `ids:` file parser. The first two bytes give the vertex count.

#include "one_line.h"

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace lapdeform;
    if (size < 2 || size > 16 * 1024)
        return -1;
    const std::size_t n_vertices = data[0] | (static_cast<std::size_t>(data[1]) << 8);
    std::istringstream in(std::string(reinterpret_cast<const char*>(data + 2), size - 2));
    try
    {
        const VertexIndices ids = read_vertex_ids(in, "fuzz", n_vertices);
        // The contract: sorted, unique, in range.
        if (!std::is_sorted(ids.begin(), ids.end()) ||
            std::adjacent_find(ids.begin(), ids.end()) != ids.end() ||
            (!ids.empty() && (ids.front() < 0 || static_cast<std::size_t>(ids.back()) >= n_vertices)))
            std::abort();
    }
    catch (const Error& e)
    {
        fuzz::check_one_line(e.what());
    }
    return 0;
}
