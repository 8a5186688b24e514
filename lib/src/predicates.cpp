#include <lapdeform/predicates.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace lapdeform {

namespace {

// The sign stages of the predicates below: double with an a-priori error bound; exact
// expansion arithmetic where the coordinate differences are exact in double (nearby points, so
// nearly always where the first stage fails: the exactly degenerate configurations of grids
// and of shells offset along axis-aligned normals); otherwise quadruple precision (113-bit
// significand, software arithmetic in libgcc).
__extension__ typedef __float128 Quad;

// Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
// Predicates" (1997): a sum of doubles whose components do not overlap, in increasing order of
// magnitude, so that its sign is its largest component's. An addition adds at most one
// component: room for orient3d's 24.
class Expansion
{
  public:
    // Adds x exactly (Grow-Expansion, zero components dropped).
    void add(double x)
    {
        int kept = 0;
        for (int i = 0; i < size_; ++i) {
            const auto [sum, error] = two_sum(x, terms_[i]);
            x = sum;
            if (error != 0.0)
                terms_[kept++] = error;
        }
        if (x != 0.0)
            terms_[kept++] = x;
        size_ = kept;
    }
    void add_product(double a, double b)  // a·b exactly
    {
        const double p = a * b;
        add(std::fma(a, b, -p));
        add(p);
    }
    void add_scaled(const Expansion& e, double b)  // e·b exactly
    {
        for (int i = 0; i < e.size_; ++i)
            add_product(e.terms_[i], b);
    }
    int sign() const { return size_ == 0 ? 0 : terms_[size_ - 1] > 0.0 ? 1 : -1; }

  private:
    static std::pair<double, double> two_sum(double a, double b)
    {
        const double sum = a + b, b_virtual = sum - a, a_virtual = sum - b_virtual;
        return {sum, (a - a_virtual) + (b - b_virtual)};
    }
    std::array<double, 24> terms_{};
    int size_ = 0;
};

// a − b when double computes it exactly (Sterbenz: within a factor 2 of each other, or an
// operand zero), else nothing.
std::optional<double> exact_difference(double a, double b)
{
    const double difference = a - b, b_virtual = a - difference, a_virtual = difference + b_virtual;
    if ((a - a_virtual) + (b_virtual - b) != 0.0)
        return std::nullopt;
    return difference;
}

// det[a − d; b − d; c − d] in double with Shewchuk's a-priori bound o3derrboundA = (7 + 56ε)ε
// (which covers the differences too): its sign, or nothing when the bound does not exclude 0.
std::optional<int> filtered_orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    const Vec3 ad = a - d, bd = b - d, cd = c - d;
    const double bc_yz = bd.y() * cd.z(), bc_zy = bd.z() * cd.y();
    const double ca_yz = cd.y() * ad.z(), ca_zy = cd.z() * ad.y();
    const double ab_yz = ad.y() * bd.z(), ab_zy = ad.z() * bd.y();
    const double det = ad.x() * (bc_yz - bc_zy) + bd.x() * (ca_yz - ca_zy) + cd.x() * (ab_yz - ab_zy);
    const double permanent = (std::abs(bc_yz) + std::abs(bc_zy)) * std::abs(ad.x()) +
                             (std::abs(ca_yz) + std::abs(ca_zy)) * std::abs(bd.x()) +
                             (std::abs(ab_yz) + std::abs(ab_zy)) * std::abs(cd.x());
    constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
    const double bound = (7 + 56 * eps) * eps * permanent;
    if (det > bound)
        return 1;
    if (det < -bound)
        return -1;
    return std::nullopt;
}

// The same determinant's exact sign when the nine differences are exact, else nothing.
// Products that underflow are outside its assumptions, as in Shewchuk's predicates.
std::optional<int> exact_orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    std::array<double, 9> x{};  // a − d, b − d, c − d
    const std::array<const Vec3*, 3> rows = {&a, &b, &c};
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
            const std::optional<double> difference = exact_difference((*rows[i])[k], d[k]);
            if (!difference)
                return std::nullopt;
            x[3 * i + k] = *difference;
        }
    // Expanded along the first column: Σ_i (row i)_x · (minor of the other two rows in y, z).
    // A minor whose two products round alike, with the same error, is exactly 0: the common
    // case of a degenerate configuration, so it is skipped before any expansion is formed.
    Expansion det;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const double u = x[3 * j + 1], v = x[3 * k + 2], w = x[3 * j + 2], z = x[3 * k + 1];
        const double uv = u * v, wz = w * z;
        if (x[3 * i] == 0.0 || (uv == wz && std::fma(u, v, -uv) == std::fma(w, z, -wz)))
            continue;
        Expansion minor;
        minor.add_product(u, v);
        minor.add_product(-w, z);
        det.add_scaled(minor, x[3 * i]);
    }
    return det.sign();
}

// The same determinant in quadruple precision with the bound scaled to it: its sign, or 0 when
// that cannot sign it either (a configuration degenerate to within ~1e-33).
int quad_orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    auto q = [](double x) { return static_cast<Quad>(x); };
    auto abs = [](Quad x) { return x < 0 ? -x : x; };
    const Quad adx = q(a.x()) - q(d.x()), ady = q(a.y()) - q(d.y()), adz = q(a.z()) - q(d.z());
    const Quad bdx = q(b.x()) - q(d.x()), bdy = q(b.y()) - q(d.y()), bdz = q(b.z()) - q(d.z());
    const Quad cdx = q(c.x()) - q(d.x()), cdy = q(c.y()) - q(d.y()), cdz = q(c.z()) - q(d.z());
    const Quad bc = bdy * cdz - bdz * cdy, ca = cdy * adz - cdz * ady, ab = ady * bdz - adz * bdy;
    const Quad det = adx * bc + bdx * ca + cdx * ab;
    const Quad permanent = (abs(bdy * cdz) + abs(bdz * cdy)) * abs(adx) + (abs(cdy * adz) + abs(cdz * ady)) * abs(bdx) +
                           (abs(ady * bdz) + abs(adz * bdy)) * abs(cdx);
    const Quad bound = static_cast<Quad>(7.0e-34) * permanent;
    return det > bound ? 1 : det < -bound ? -1 : 0;
}

}  // namespace

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    // The stages sign det[a − d; b − d; c − d], Shewchuk's orientation: the negation of ours.
    std::optional<int> sign = filtered_orient3d(a, b, c, d);
    if (!sign)
        sign = exact_orient3d(a, b, c, d);
    return -(sign ? *sign : quad_orient3d(a, b, c, d));
}

// Shewchuk's orient2d with his bound ccwerrboundA = (3 + 16ε)ε, then the later stages of
// orient3d.
int orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c)
{
    const double left = (a.x() - c.x()) * (b.y() - c.y());
    const double right = (a.y() - c.y()) * (b.x() - c.x());
    const double det = left - right;
    constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
    if (std::abs(det) > (3 + 16 * eps) * eps * (std::abs(left) + std::abs(right)))
        return det > 0.0 ? 1 : -1;
    const std::optional<double> acx = exact_difference(a.x(), c.x()), acy = exact_difference(a.y(), c.y());
    const std::optional<double> bcx = exact_difference(b.x(), c.x()), bcy = exact_difference(b.y(), c.y());
    if (acx && acy && bcx && bcy) {
        Expansion exact;
        exact.add_product(*acx, *bcy);
        exact.add_product(-*acy, *bcx);
        return exact.sign();
    }
    auto q = [](double x) { return static_cast<Quad>(x); };
    const Quad ql = (q(a.x()) - q(c.x())) * (q(b.y()) - q(c.y())), qr = (q(a.y()) - q(c.y())) * (q(b.x()) - q(c.x()));
    const Quad exact = ql - qr, bound = static_cast<Quad>(3.0e-34) * ((ql < 0 ? -ql : ql) + (qr < 0 ? -qr : qr));
    return exact > bound ? 1 : exact < -bound ? -1 : 0;
}

namespace {

using Vec2 = Eigen::Vector2d;

// The two coordinates left when the dominant axis of `normal` is dropped: a projection that
// keeps a plane with that normal non-degenerate.
struct Projection
{
    int u = 0, v = 1;
    explicit Projection(const Vec3& normal)
    {
        int k = 0;
        normal.cwiseAbs().maxCoeff(&k);
        u = (k + 1) % 3;
        v = (k + 2) % 3;
    }
    Vec2 operator()(const Vec3& p) const { return {p[u], p[v]}; }
};

// Closed 1D intervals [a0, a1] and [b0, b1] (either order) overlap.
bool intervals_overlap(double a0, double a1, double b0, double b1)
{
    return std::max(std::min(a0, a1), std::min(b0, b1)) <= std::min(std::max(a0, a1), std::max(b0, b1));
}

// Closed segments [p, q] and [r, s] of the plane have a point in common.
bool segments_intersect_2d(const Vec2& p, const Vec2& q, const Vec2& r, const Vec2& s)
{
    const int o1 = orient2d(p, q, r), o2 = orient2d(p, q, s);
    const int o3 = orient2d(r, s, p), o4 = orient2d(r, s, q);
    if (o1 * o2 > 0 || o3 * o4 > 0)
        return false;
    if (o1 == 0 && o2 == 0 && o3 == 0 && o4 == 0)  // collinear: compare extents on both axes
        return intervals_overlap(p.x(), q.x(), r.x(), s.x()) && intervals_overlap(p.y(), q.y(), r.y(), s.y());
    return true;
}

// Closed point-in-triangle test in the plane, either orientation.
bool point_in_triangle_2d(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c)
{
    const int s0 = orient2d(a, b, p), s1 = orient2d(b, c, p), s2 = orient2d(c, a, p);
    return !((s0 < 0 || s1 < 0 || s2 < 0) && (s0 > 0 || s1 > 0 || s2 > 0));
}

// Closed segments of space: coplanar, then tested in a projection that keeps them apart.
bool segments_intersect_3d(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s)
{
    if (orient3d(p, q, r, s) != 0)
        return false;
    Vec3 normal = (q - p).cross(s - r);
    if (normal == Vec3::Zero())
        normal = (q - p).cross(r - p);
    if (normal == Vec3::Zero())
        normal = (s - r).cross(p - r);
    if (normal == Vec3::Zero())  // all four points on one line
        return intervals_overlap(p.x(), q.x(), r.x(), s.x()) && intervals_overlap(p.y(), q.y(), r.y(), s.y()) &&
               intervals_overlap(p.z(), q.z(), r.z(), s.z());
    const Projection project(normal);
    return segments_intersect_2d(project(p), project(q), project(r), project(s));
}

}  // namespace

bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c)
{
    const Vec3 normal = (b - a).cross(c - a);
    if (normal == Vec3::Zero())
        return segments_intersect_3d(p, q, a, b) || segments_intersect_3d(p, q, b, c) ||
               segments_intersect_3d(p, q, c, a);
    const int sp = orient3d(a, b, c, p), sq = orient3d(a, b, c, q);
    if (sp * sq > 0)
        return false;
    // The line pq against the three sides (all zero: the line lies in the plane, within rounding).
    const int s0 = orient3d(p, q, a, b), s1 = orient3d(p, q, b, c), s2 = orient3d(p, q, c, a);
    if ((sp == 0 && sq == 0) || (s0 == 0 && s1 == 0 && s2 == 0))  // coplanar: decided in the plane
    {
        const Projection project(normal);
        const Vec2 p2 = project(p), q2 = project(q), a2 = project(a), b2 = project(b), c2 = project(c);
        return point_in_triangle_2d(p2, a2, b2, c2) || point_in_triangle_2d(q2, a2, b2, c2) ||
               segments_intersect_2d(p2, q2, a2, b2) || segments_intersect_2d(p2, q2, b2, c2) ||
               segments_intersect_2d(p2, q2, c2, a2);
    }
    // The segment meets the plane in one point; it lies in the triangle when the line pq passes
    // on the same side of all three sides.
    return !((s0 < 0 || s1 < 0 || s2 < 0) && (s0 > 0 || s1 > 0 || s2 > 0));
}

bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                         const Vec3& b2)
{
    // Quick rejection (Möller 1997): one triangle strictly on one side of the other's plane.
    const int sb0 = orient3d(a0, a1, a2, b0), sb1 = orient3d(a0, a1, a2, b1),
              sb2 = orient3d(a0, a1, a2, b2);
    if ((sb0 > 0 && sb1 > 0 && sb2 > 0) || (sb0 < 0 && sb1 < 0 && sb2 < 0))
        return false;
    const int sa0 = orient3d(b0, b1, b2, a0), sa1 = orient3d(b0, b1, b2, a1),
              sa2 = orient3d(b0, b1, b2, a2);
    if ((sa0 > 0 && sa1 > 0 && sa2 > 0) || (sa0 < 0 && sa1 < 0 && sa2 < 0))
        return false;
    // Two triangles meet iff a side of one meets the other: the ends of their common part lie
    // on sides (non-coplanar), and coplanar overlaps contain a crossing of sides or a corner.
    return segment_intersects_triangle(a0, a1, b0, b1, b2) || segment_intersects_triangle(a1, a2, b0, b1, b2) ||
           segment_intersects_triangle(a2, a0, b0, b1, b2) || segment_intersects_triangle(b0, b1, a0, a1, a2) ||
           segment_intersects_triangle(b1, b2, a0, a1, a2) || segment_intersects_triangle(b2, b0, a0, a1, a2);
}

bool triangles_intersect_apart_from_shared(const Triangle& t, const std::array<Vec3, 3>& tp, const Triangle& u,
                                           const std::array<Vec3, 3>& up)
{
    int shared = 0, ti = -1, ui = -1;  // ti, ui: the corners of a shared vertex
    int tj = -1, uj = -1;              // a second shared vertex
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (t[i] == u[j])
            {
                if (shared == 0)
                    ti = i, ui = j;
                else
                    tj = i, uj = j;
                ++shared;
            }
    if (shared == 0)
        return triangles_intersect(tp[0], tp[1], tp[2], up[0], up[1], up[2]);
    if (shared >= 3)
        return false;
    if (shared == 1)
        return segment_intersects_triangle(tp[(ti + 1) % 3], tp[(ti + 2) % 3], up[0], up[1], up[2]) ||
               segment_intersects_triangle(up[(ui + 1) % 3], up[(ui + 2) % 3], tp[0], tp[1], tp[2]);
    // A shared edge (v, w); the opposite corners are the ones not shared.
    const Vec3& v = tp[ti];
    const Vec3& w = tp[tj];
    static_cast<void>(uj);
    const Vec3& t_other = tp[3 - ti - tj];
    const Vec3& u_other = up[3 - ui - uj];
    if (orient3d(v, w, t_other, u_other) != 0)
        return false;
    // Coplanar: a fold when both lie on one side of the edge (or one is degenerate onto it).
    return (w - v).cross(t_other - v).dot((w - v).cross(u_other - v)) >= 0.0;
}

}  // namespace lapdeform
