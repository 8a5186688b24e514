// libFuzzer target: the viewer's script language (`lapdeform view --script FILE`), parsed as the
// viewer parses it before opening its window. A script either parses into commands whose values
// hold what the language promises (finite numbers, a nonzero axis, fps ≥ 1, a .png screenshot)
// or is refused by an InvalidInput of one line naming the file and the line.

#include "one_line.h"
#include <lapdeform/view/script.h>

#include <lapdeform/errors.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <variant>

namespace
{

using namespace lapdeform;
using namespace lapdeform::view;

void check(bool condition)
{
    if (!condition)
        std::abort();
}

struct Holds
{
    void operator()(const script::SetRotation& c) const
    {
        check(c.axis.allFinite() && c.axis.norm() > 0.0 && std::isfinite(c.degrees));
    }
    void operator()(const script::SetTranslation& c) const { check(c.translation.allFinite()); }
    void operator()(const script::SetHandle& c) const
    {
        for (const std::string& s : c.handle)
            check(!s.empty() && s != "none");
    }
    void operator()(const script::SetRefinement& c) const
    {
        check(c.iterations >= 0 && std::isfinite(c.tolerance) && c.tolerance >= 0.0);
    }
    void operator()(const script::Screenshot& c) const
    {
        check(std::filesystem::path(c.path).extension() == ".png");
    }
    void operator()(const script::MeasureFps& c) const
    {
        check(c.frames >= 1 && c.frames <= kMaxFpsFrames);
    }
    template <class Other> void operator()(const Other&) const {}
};

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size > 4096)
        return -1;
    std::istringstream text(std::string(reinterpret_cast<const char*>(data), size));
    try
    {
        const Script script = parse_script(text, "edit.txt");
        int previous = 0;
        for (const ScriptLine& line : script.lines)
        {
            check(line.number > previous);
            previous = line.number;
            std::visit(Holds{}, line.command);
        }
    }
    catch (const InvalidInput& e)
    {
        const std::string message = e.what();
        check(message.rfind("edit.txt line ", 0) == 0);
        fuzz::check_one_line(message);  // whatever the script's words hold
    }
    return 0;
}
