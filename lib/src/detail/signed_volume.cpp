#include "signed_volume.h"

#include <Eigen/Geometry>

namespace lapdeform::detail {

double six_signed_volume(const Positions& x, const std::vector<Triangle>& triangles)
{
    if (triangles.empty())
        return 0.0;
    const Vec3 c = x.row(triangles.front()[0]).transpose();
    double six_volume = 0.0;
    Vec3 twice_area = Vec3::Zero();  // ΣN_f
    for (const auto& [a, b, d] : triangles)
    {
        const Vec3 p0 = x.row(a).transpose() - c;
        const Vec3 p1 = x.row(b).transpose() - c;
        const Vec3 p2 = x.row(d).transpose() - c;
        six_volume += p0.dot(p1.cross(p2));
        twice_area += (p1 - p0).cross(p2 - p0);
    }
    return six_volume + c.dot(twice_area);
}

}  // namespace lapdeform::detail
