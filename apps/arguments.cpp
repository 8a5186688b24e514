#include "arguments.h"

#include "graph_options.h"
#include "output.h"

#include <lapdeform/errors.h>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <vector>

namespace lapdeform::cli {

namespace {

[[noreturn]] void fail(std::string_view option, std::string_view text, const std::string& what)
{
    throw InvalidInput(std::string(option) + " '" + std::string(text) + "': " + what);
}

double parse_number(std::string_view option, std::string_view whole, std::string_view token)
{
    double value = 0.0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || error != std::errc() || end != token.data() + token.size())
        fail(option, whole, "'" + std::string(token) + "' is not a number");
    if (!std::isfinite(value))
        fail(option, whole, "'" + std::string(token) + "' is not finite");
    return value;
}

}  // namespace

double parse_number(std::string_view option, std::string_view text)
{
    return parse_number(option, text, text);
}

namespace {

std::vector<double> parse_list(std::string_view option, std::string_view whole, std::string_view text)
{
    std::vector<double> values;
    std::size_t start = 0;
    while (true)
    {
        const std::size_t comma = text.find(',', start);
        values.push_back(parse_number(option, whole, text.substr(start, comma - start)));
        if (comma == std::string_view::npos)
            return values;
        start = comma + 1;
    }
}

}  // namespace

Vec3 parse_vec3(std::string_view option, std::string_view text)
{
    const auto v = parse_list(option, text, text);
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
        const auto v = parse_list(option, text, axis);
        if (v.size() != 3)
            fail(option, text, "the axis is x, y, z or three numbers AX,AY,AZ");
        r.axis = Vec3(v[0], v[1], v[2]);
        const double length = r.axis.stableNorm();
        if (!(length > 0.0) || !std::isfinite(length))
            fail(option, text, "the axis must be a non-zero direction");
    }
    r.degrees = parse_number(option, text, text.substr(colon + 1));
    return r;
}

Falloff parse_falloff(std::string_view option, std::string_view text)
{
    const std::size_t colon = text.find(':');
    Falloff f;
    f.kind = parse_enum<FalloffKind>(option, text.substr(0, colon));
    if (colon != std::string_view::npos)
    {
        if (f.kind != FalloffKind::Sigmoid)
            fail(option, text, "only sigmoid takes constants (sigmoid:A,B)");
        const auto v = parse_list(option, text, text.substr(colon + 1));
        if (v.size() != 2)
            fail(option, text, "expected sigmoid:A,B");
        if (!(v[0] > 0.0))
            fail(option, text, "the slope A must be positive (the strength falls away from the handle)");
        f.sigmoid_slope = v[0];
        f.sigmoid_offset = v[1];
    }
    return f;
}

std::string falloff_name(const Falloff& f)
{
    std::string n(to_string(f.kind));
    if (f.kind == FalloffKind::Sigmoid)
        n += ':' + format_exact(f.sigmoid_slope) + ',' + format_exact(f.sigmoid_offset);
    return n;
}

nlohmann::json options_json(const DeformationOptions& o)
{
    return {
        {"weights", to_string(o.laplacian.weighting)},
        {"normalization", to_string(o.laplacian.normalization)},
        {"clamp_negative", o.laplacian.clamp_negative},
        {"degenerate_triangles", to_string(o.laplacian.degenerate)},
        {"distance", to_string(o.strength.distance)},
        {"falloff", falloff_name(o.strength.falloff)},
        {"interp", to_string(o.interpolation)},
        {"solver", to_string(o.solver)},
        {"ordering", to_string(o.ordering)},
        {"constraints", to_string(o.constraints)},
        {"method", to_string(o.method)},
        {"graph_weight", o.graph_weight},
        {"graph_energy", to_string(o.graph_energy)},
        {"handle_weight", o.handle_weight},
        {"fixed_weight", o.fixed_weight},
        {"rotation_iterations", o.rotation_iterations},
        {"rotation_tolerance", o.rotation_tolerance},
        {"preserve_volume", o.preserve_volume},
    };
}

std::string option_flags(const DeformationOptions& o)
{
    std::string f = "--weights " + std::string(to_string(o.laplacian.weighting)) +
                    " --normalization " + std::string(to_string(o.laplacian.normalization)) +
                    " --degenerate " + std::string(to_string(o.laplacian.degenerate));
    if (o.laplacian.clamp_negative)
        f += " --clamp";
    f += " --distance " + std::string(to_string(o.strength.distance)) + " --falloff " +
         falloff_name(o.strength.falloff) + " --interp " + std::string(to_string(o.interpolation)) +
         " --solver " + std::string(to_string(o.solver)) + " --ordering " +
         std::string(to_string(o.ordering)) + " --constraints " + std::string(to_string(o.constraints)) +
         " --handle-weight " + format_exact(o.handle_weight) + " --fixed-weight " +
         format_exact(o.fixed_weight) + " --method " + std::string(to_string(o.method));
    if (o.method == Method::Volumetric)
        f += " --graph-energy " + std::string(to_string(o.graph_energy)) + " --graph-weight " +
             format_exact(o.graph_weight) + graph_flags(o.graph);
    if (o.rotation_iterations > 0)
        f += " --rotation-iterations " + std::to_string(o.rotation_iterations) +
             " --rotation-tolerance " + format_exact(o.rotation_tolerance);
    if (o.preserve_volume)
        f += " --preserve-volume";
    return f;
}

}  // namespace lapdeform::cli
