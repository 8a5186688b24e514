#include "arguments.h"

#include <lapdeform/errors.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

namespace lapdeform::cli {

nlohmann::json options_json(const DeformationOptions& o)
{
    nlohmann::json j = nlohmann::json::object();
    for (const options::OptionSpec& s : options::option_table())
    {
        if (!s.print)
            continue;
        const std::string text = s.print(o);
        const std::string key(s.key);
        switch (s.kind)
        {
        case options::ValueKind::Switch: j[key] = text == "true"; break;
        case options::ValueKind::Real: j[key] = parse_number(s.flag, text); break;
        case options::ValueKind::Integer: j[key] = std::stoi(text); break;
        case options::ValueKind::Choice:
        case options::ValueKind::Falloff: j[key] = text; break;
        }
    }
    return j;
}

}  // namespace lapdeform::cli
