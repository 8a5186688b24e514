#include "detail/message.h"
#include "detail/parse_finite.h"

#include <lapdeform/camera.h>
#include <lapdeform/errors.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>

namespace lapdeform {

namespace {

constexpr double kDegree = EIGEN_PI / 180.0;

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
    if (comma == std::string_view::npos || !detail::parse_finite(text.substr(0, comma), view.azimuth) ||
        !detail::parse_finite(text.substr(comma + 1), view.elevation))
        throw InvalidInput("view " + quote(text) +
                           ": expected front, side, top or AZ,EL in degrees");
    if (view.elevation < -90.0 || view.elevation > 90.0)
        throw InvalidInput("view " + quote(text) + ": the elevation must be in [-90, 90]");
    return view;
}

Mat3 view_rotation(const View& view)
{
    if (!std::isfinite(view.azimuth) || !(view.elevation >= -90.0 && view.elevation <= 90.0))
        throw InvalidInput("the view's azimuth must be finite and its elevation in [-90, 90], not " +
                           detail::shown(view.azimuth) + "," + detail::shown(view.elevation));
    const double a = view.azimuth * kDegree;
    const double e = view.elevation * kDegree;
    const Vec3 towards(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a));
    // Straight down (up), +y cannot be up on the screen: the far side, −z (+z), is.
    const Vec3 world_up = std::abs(towards.y()) > 1.0 - 1e-9
                              ? Vec3(Vec3(-std::sin(a), 0.0, -std::cos(a)) * (towards.y() > 0 ? 1.0 : -1.0))
                              : Vec3(Vec3::UnitY());
    const Vec3 right = world_up.cross(towards).normalized();
    Mat3 r;
    r.row(0) = right.transpose();
    r.row(1) = towards.cross(right).transpose();
    r.row(2) = towards.transpose();
    return r;
}

}  // namespace lapdeform
