// libFuzzer target: the selection parser (`group:`, `ids:`, `sphere:`, `box:`, `slab:`, `all`)
// and the resolution of what it accepts (except ids:, which reads a file) on a small mesh.

#include "one_line.h"

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>
#include <lapdeform/shapes.h>

#include <string_view>
#include <variant>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace lapdeform;
    static const Shape bar = make_bar(10.0, 1.0, 4, 2);
    if (size > 4096)
        return -1;
    const std::string_view spec(reinterpret_cast<const char*>(data), size);
    try
    {
        const Selection selection = parse_selection(spec);
        if (!std::holds_alternative<IdsSelection>(selection))
            (void)select_vertices(selection, bar.mesh, bar.groups);
    }
    catch (const Error& e)
    {
        fuzz::check_one_line(e.what());
    }
    return 0;
}
