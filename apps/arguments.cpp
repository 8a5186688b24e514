#include "arguments.h"

#include <lapdeform/errors.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

namespace lapdeform::cli {

namespace {

[[noreturn]] void fail(std::string_view option, std::string_view text, const std::string& what)
{
    throw InvalidInput(std::string(option) + " '" + std::string(text) + "': " + what);
}

std::vector<double> parse_list(std::string_view option, std::string_view text)
{
    std::vector<double> values;
    std::size_t start = 0;
    while (true)
    {
        const std::size_t comma = text.find(',', start);
        values.push_back(parse_number(option, text.substr(start, comma - start)));
        if (comma == std::string_view::npos)
            return values;
        start = comma + 1;
    }
}

}  // namespace

Vec3 parse_vec3(std::string_view option, std::string_view text)
{
    const auto v = parse_list(option, text);
    if (v.size() != 3)
        fail(option, text, "expected three comma-separated numbers X,Y,Z");
    return {v[0], v[1], v[2]};
}

Rotation parse_rotation(std::string_view option, std::string_view text)
{
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos)
        fail(option, text, "expected AXIS:DEGREES, AXIS one of x, y, z or AX,AY,AZ");
    const std::string_view axis = text.substr(0, colon);
    Rotation r;
    if (axis == "x" || axis == "X")
        r.axis = Vec3::UnitX();
    else if (axis == "y" || axis == "Y")
        r.axis = Vec3::UnitY();
    else if (axis == "z" || axis == "Z")
        r.axis = Vec3::UnitZ();
    else
    {
        const auto v = parse_list(option, axis);
        if (v.size() != 3)
            fail(option, text, "the axis is x, y, z or three numbers AX,AY,AZ");
        r.axis = Vec3(v[0], v[1], v[2]);
        const double length = r.axis.stableNorm();
        if (!(length > 0.0) || !std::isfinite(length))
            fail(option, text, "the axis must be a non-zero direction");
    }
    r.degrees = parse_number(option, text.substr(colon + 1));
    return r;
}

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
