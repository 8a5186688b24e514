#include <lapdeform/render.h>

#include <cassert>
#include <charconv>
#include <cmath>
#include <string>

namespace lapdeform {

Triangles triangles(const Mesh& mesh)
{
    Triangles f(static_cast<Eigen::Index>(mesh.n_faces()), 3);
    for (const auto face : mesh.faces())
    {
        int k = 0;
        for (const auto v : mesh.fv_range(face))
        {
            assert(k < 3 && "triangles: every face must be a triangle");
            f(face.idx(), k++) = v.idx();
        }
    }
    return f;
}

Rgb Image::at(int x, int y) const
{
    const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    return {p[0], p[1], p[2]};
}

namespace {

bool parse_number(std::string_view text, double& value)
{
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return ec == std::errc() && ptr == end && std::isfinite(value);
}

}  // namespace

View parse_view(std::string_view text)
{
    if (text == "front")
        return {0.0, 0.0};
    if (text == "side")
        return {90.0, 0.0};
    if (text == "top")
        return {0.0, 90.0};
    const std::size_t comma = text.find(',');
    View view;
    if (comma == std::string_view::npos || !parse_number(text.substr(0, comma), view.azimuth) ||
        !parse_number(text.substr(comma + 1), view.elevation))
        throw InvalidInput("view '" + std::string(text) +
                           "': expected front, side, top or AZ,EL in degrees");
    if (view.elevation < -90.0 || view.elevation > 90.0)
        throw InvalidInput("view '" + std::string(text) + "': the elevation must be in [-90, 90]");
    return view;
}

}  // namespace lapdeform
