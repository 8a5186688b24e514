#pragma once
// The signed volume of a set of triangles, formed near them rather than at the origin.

#include <lapdeform/types.h>

#include <Eigen/Geometry>

#include <cstddef>

namespace lapdeform::detail {

/// Six times the signed volume Σ_f p0 · (p1 × p2) of the triangles `corners(k)`, k < count (each
/// three row indices into `x`). With p = p' + c for the first corner c, each term is
/// p0' · (p1' × p2') + c · N_f, N_f = (p1 − p0) × (p2 − p0): the sum is the same for any c, but the
/// products are of coordinates about the surface, so a surface far from the origin keeps its
/// digits (coordinates of 2e3 summed at the origin cancel to about 1e-8 of a unit sphere's
/// volume). c · ΣN_f vanishes for a closed surface and keeps an open one's value the cone from
/// the origin.
template <typename Corners>
double six_signed_volume(const Positions& x, std::size_t count, Corners corners)
{
    if (count == 0)
        return 0.0;
    const Vec3 c = x.row(corners(0)[0]).transpose();
    double six_volume = 0.0;
    Vec3 twice_area = Vec3::Zero();  // ΣN_f
    for (std::size_t k = 0; k < count; ++k)
    {
        const auto v = corners(k);
        const Vec3 p0 = x.row(v[0]).transpose() - c, p1 = x.row(v[1]).transpose() - c,
                   p2 = x.row(v[2]).transpose() - c;
        six_volume += p0.dot(p1.cross(p2));
        twice_area += (p1 - p0).cross(p2 - p0);
    }
    return six_volume + c.dot(twice_area);
}

}  // namespace lapdeform::detail
