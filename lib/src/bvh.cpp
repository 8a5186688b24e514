#include <lapdeform/bvh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>

namespace lapdeform {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int leaf_size = 4;       // triangles per BVH leaf
constexpr int point_leaf_size = 8; // points searched by brute force in a k-d range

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

// (b − a) × (c − a) · (d − a): positive when d lies on the side of plane (a, b, c) its normal
// points to (the negated det of `filtered_orient3d`), through the stages above; 0 when
// degenerate.
double orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    std::optional<int> sign = filtered_orient3d(a, b, c, d);
    if (!sign)
        sign = exact_orient3d(a, b, c, d);
    return -(sign ? *sign : quad_orient3d(a, b, c, d));  // callers use the sign alone
}

using Vec2 = Eigen::Vector2d;

// Positive when a, b, c turn counter-clockwise: Shewchuk's orient2d, det[a − c; b − c] (so
// swapping a and b negates it exactly), with his bound ccwerrboundA = (3 + 16ε)ε and the same
// later stages as orient3d.
double orient2d(const Vec2& a, const Vec2& b, const Vec2& c)
{
    const double left = (a.x() - c.x()) * (b.y() - c.y());
    const double right = (a.y() - c.y()) * (b.x() - c.x());
    const double det = left - right;
    constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
    if (std::abs(det) > (3 + 16 * eps) * eps * (std::abs(left) + std::abs(right)))
        return det;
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
    return exact > bound ? 1.0 : exact < -bound ? -1.0 : 0.0;
}

int sign_of(double x) { return (x > 0.0) - (x < 0.0); }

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
    const int o1 = sign_of(orient2d(p, q, r)), o2 = sign_of(orient2d(p, q, s));
    const int o3 = sign_of(orient2d(r, s, p)), o4 = sign_of(orient2d(r, s, q));
    if (o1 * o2 > 0 || o3 * o4 > 0)
        return false;
    if (o1 == 0 && o2 == 0 && o3 == 0 && o4 == 0)  // collinear: compare extents on both axes
        return intervals_overlap(p.x(), q.x(), r.x(), s.x()) && intervals_overlap(p.y(), q.y(), r.y(), s.y());
    return true;
}

// Closed point-in-triangle test in the plane, either orientation.
bool point_in_triangle_2d(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c)
{
    const int s0 = sign_of(orient2d(a, b, p)), s1 = sign_of(orient2d(b, c, p)), s2 = sign_of(orient2d(c, a, p));
    return !((s0 < 0 || s1 < 0 || s2 < 0) && (s0 > 0 || s1 > 0 || s2 > 0));
}

// Closed segments of space: coplanar, then tested in a projection that keeps them apart.
bool segments_intersect_3d(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s)
{
    if (orient3d(p, q, r, s) != 0.0)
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

// Ericson, Real-Time Collision Detection, 5.1.5: the point of triangle (a, b, c) closest to p.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0)
        return a;
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return a + (d1 / (d1 - d3)) * ab;
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denominator = va + vb + vc;
    if (denominator == 0.0)  // degenerate triangle: the nearest of its sides' closest points
    {
        auto on_segment = [&p](const Vec3& s, const Vec3& e) {
            const Vec3 d = e - s;
            const double l2 = d.squaredNorm();
            return l2 == 0.0 ? s : Vec3(s + std::clamp((p - s).dot(d) / l2, 0.0, 1.0) * d);
        };
        Vec3 best = on_segment(a, b);
        for (const Vec3& candidate : {on_segment(b, c), on_segment(c, a)})
            if ((candidate - p).squaredNorm() < (best - p).squaredNorm())
                best = candidate;
        return best;
    }
    return a + ab * (vb / denominator) + ac * (vc / denominator);
}

double squared_distance(const Box3& box, const Vec3& p)
{
    return (p - p.cwiseMax(box.min()).cwiseMin(box.max())).squaredNorm();
}

// Slab test of the ray origin + t·direction, t ∈ [0, max_t], against `box`.
bool ray_hits_box(const Box3& box, const Vec3& origin, const Vec3& direction, double max_t)
{
    double t0 = 0.0, t1 = max_t;
    for (int k = 0; k < 3; ++k)
    {
        if (direction[k] == 0.0)
        {
            if (origin[k] < box.min()[k] || origin[k] > box.max()[k])
                return false;
            continue;
        }
        double a = (box.min()[k] - origin[k]) / direction[k];
        double b = (box.max()[k] - origin[k]) / direction[k];
        if (a > b)
            std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1)
            return false;
    }
    return true;
}

// Möller & Trumbore 1997, edges included: the ray parameter of the hit, or nothing.
std::optional<double> ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b,
                                   const Vec3& c)
{
    const Vec3 e1 = b - a, e2 = c - a;
    const Vec3 h = direction.cross(e2);
    const double det = e1.dot(h);
    if (det == 0.0)
        return std::nullopt;
    const double inv = 1.0 / det;
    const Vec3 s = origin - a;
    const double u = inv * s.dot(h);
    if (u < 0.0 || u > 1.0)
        return std::nullopt;
    const Vec3 q = s.cross(e1);
    const double v = inv * direction.dot(q);
    if (v < 0.0 || u + v > 1.0)
        return std::nullopt;
    return inv * e2.dot(q);
}

bool has_corner(const Triangle& t, int vertex) { return t[0] == vertex || t[1] == vertex || t[2] == vertex; }

}  // namespace

bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c)
{
    const Vec3 normal = (b - a).cross(c - a);
    if (normal == Vec3::Zero())
        return segments_intersect_3d(p, q, a, b) || segments_intersect_3d(p, q, b, c) ||
               segments_intersect_3d(p, q, c, a);
    const int sp = sign_of(orient3d(a, b, c, p)), sq = sign_of(orient3d(a, b, c, q));
    if (sp * sq > 0)
        return false;
    // The line pq against the three sides (all zero: the line lies in the plane, within rounding).
    const int s0 = sign_of(orient3d(p, q, a, b)), s1 = sign_of(orient3d(p, q, b, c)), s2 = sign_of(orient3d(p, q, c, a));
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
    const int sb0 = sign_of(orient3d(a0, a1, a2, b0)), sb1 = sign_of(orient3d(a0, a1, a2, b1)),
              sb2 = sign_of(orient3d(a0, a1, a2, b2));
    if ((sb0 > 0 && sb1 > 0 && sb2 > 0) || (sb0 < 0 && sb1 < 0 && sb2 < 0))
        return false;
    const int sa0 = sign_of(orient3d(b0, b1, b2, a0)), sa1 = sign_of(orient3d(b0, b1, b2, a1)),
              sa2 = sign_of(orient3d(b0, b1, b2, a2));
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
    if (orient3d(v, w, t_other, u_other) != 0.0)
        return false;
    // Coplanar: a fold when both lie on one side of the edge (or one is degenerate onto it).
    return (w - v).cross(t_other - v).dot((w - v).cross(u_other - v)) >= 0.0;
}

double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p)
{
    const Vec3 x = a - p, y = b - p, z = c - p;
    const double lx = x.norm(), ly = y.norm(), lz = z.norm();
    const double numerator = x.dot(y.cross(z));
    const double denominator = lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly;
    return 2.0 * std::atan2(numerator, denominator);
}

double winding_number(const Positions& vertices, const std::vector<Triangle>& triangles, const Vec3& p)
{
    double sum = 0.0;
    for (const Triangle& t : triangles)
        sum += solid_angle(vertices.row(t[0]).transpose(), vertices.row(t[1]).transpose(),
                           vertices.row(t[2]).transpose(), p);
    return sum / (4.0 * pi);
}

std::vector<Triangle> triangles_of(const Mesh& mesh)
{
    std::vector<Triangle> triangles;
    triangles.reserve(mesh.n_faces());
    for (const auto f : mesh.faces())
    {
        Triangle t{};
        int k = 0;
        for (const auto v : mesh.fv_range(f))
            t[k++] = v.idx();
        triangles.push_back(t);
    }
    return triangles;
}

double winding_number(const Mesh& mesh, const Vec3& p) { return winding_number(positions(mesh), triangles_of(mesh), p); }

// ---------------------------------------------------------------------------------------------
// TriangleBvh

TriangleBvh::TriangleBvh(Positions vertices, std::vector<Triangle> triangles) : triangles_(std::move(triangles))
{
    points_.resize(vertices.rows());
    for (Eigen::Index v = 0; v < vertices.rows(); ++v)
        points_[v] = vertices.row(v).transpose();
    update_boxes();
    const int n = static_cast<int>(triangles_.size());
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    std::vector<Vec3> centroids(n);
    for (int t = 0; t < n; ++t)
    {
        const auto c = corners(t);
        centroids[t] = (c[0] + c[1] + c[2]) / 3.0;
    }
    nodes_.reserve(n);  // a split halves five or more, so leaves hold two or more: fewer than n nodes
    if (n > 0)
        build(0, n, centroids);
}

void TriangleBvh::update_boxes()
{
    boxes_.resize(triangles_.size());
    for (std::size_t t = 0; t < triangles_.size(); ++t)
    {
        const Triangle& f = triangles_[t];
        boxes_[t] = Box3(points_[f[0]].cwiseMin(points_[f[1]]).cwiseMin(points_[f[2]]),
                         points_[f[0]].cwiseMax(points_[f[1]]).cwiseMax(points_[f[2]]));
    }
}

int TriangleBvh::build(int first, int count, std::vector<Vec3>& centroids)
{
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Box3 box, centre_box;
    for (int k = first; k < first + count; ++k)
    {
        box.extend(boxes_[order_[k]]);
        centre_box.extend(centroids[order_[k]]);
    }
    nodes_[index].box = box;
    if (count <= leaf_size)
    {
        nodes_[index].first = first;
        nodes_[index].count = count;
        return index;
    }
    int axis = 0;
    centre_box.sizes().maxCoeff(&axis);
    const int half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
    build(first, half, centroids);
    const int right = build(first + half, count - half, centroids);
    nodes_[index].first = right;
    nodes_[index].count = 0;
    return index;
}

void TriangleBvh::refit(const Positions& vertices)
{
    for (Eigen::Index v = 0; v < vertices.rows(); ++v)
        points_[v] = vertices.row(v).transpose();
    update_boxes();
    if (!nodes_.empty())
        refit_node(0);
}

Box3 TriangleBvh::refit_node(int node)
{
    Node& n = nodes_[node];  // nodes_ is not resized while refitting
    Box3 box;
    if (n.count > 0)
        for (int k = n.first; k < n.first + n.count; ++k)
            box.extend(boxes_[order_[k]]);
    else
        box = refit_node(node + 1).merged(refit_node(n.first));
    n.box = box;
    return box;
}

void TriangleBvh::overlapping(const Box3& box, std::vector<int>& out) const
{
    out.clear();
    if (nodes_.empty())
        return;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
        const Node& n = nodes_[stack[--top]];
        if (!n.box.intersects(box))
            continue;
        if (n.count > 0)
        {
            for (int k = n.first; k < n.first + n.count; ++k)
                if (boxes_[order_[k]].intersects(box))
                    out.push_back(order_[k]);
            continue;
        }
        stack[top++] = static_cast<int>(&n - nodes_.data()) + 1;
        stack[top++] = n.first;
    }
}

void TriangleBvh::overlapping_pairs(const TriangleBvh& other, const std::vector<char>& wanted,
                                    std::vector<std::array<int, 2>>& out) const
{
    out.clear();
    if (nodes_.empty() || other.nodes_.empty())
        return;
    const bool self = &other == this;
    auto is_wanted = [&](int t) { return wanted.empty() || wanted[t] != 0; };
    // A node is wanted when a triangle below it is; nodes follow their parents, so a backward
    // sweep sees children before parents.
    std::vector<char> node_wanted(nodes_.size(), 0);
    for (int index = static_cast<int>(nodes_.size()) - 1; index >= 0; --index)
    {
        const Node& n = nodes_[index];
        if (n.count > 0)
            for (int k = n.first; k < n.first + n.count && !node_wanted[index]; ++k)
                node_wanted[index] = is_wanted(order_[k]);
        else
            node_wanted[index] = node_wanted[index + 1] || node_wanted[n.first];
    }
    auto add = [&](int a, int b) {
        if (self ? (a != b && (is_wanted(a) || is_wanted(b))) : is_wanted(a))
            if (boxes_[a].intersects(other.boxes_[b]))
                out.push_back(self ? std::array<int, 2>{std::min(a, b), std::max(a, b)} : std::array<int, 2>{a, b});
    };
    std::vector<std::pair<int, int>> stack{{0, 0}};
    while (!stack.empty())
    {
        const auto [a, b] = stack.back();
        stack.pop_back();
        const Node& na = nodes_[a];
        const Node& nb = other.nodes_[b];
        if (!(node_wanted[a] || (self && node_wanted[b])) || !na.box.intersects(nb.box))
            continue;
        if (self && a == b)  // a subtree against itself: its children against themselves and each other
        {
            if (na.count > 0)
                for (int i = na.first; i < na.first + na.count; ++i)
                    for (int j = i + 1; j < na.first + na.count; ++j)
                        add(order_[i], order_[j]);
            else
                stack.insert(stack.end(), {{a + 1, a + 1}, {na.first, na.first}, {a + 1, na.first}});
            continue;
        }
        if (na.count > 0 && nb.count > 0)
        {
            for (int i = na.first; i < na.first + na.count; ++i)
                for (int j = nb.first; j < nb.first + nb.count; ++j)
                    add(order_[i], other.order_[j]);
            continue;
        }
        // Split the larger node (a leaf cannot be split).
        const bool split_a = nb.count > 0 || (na.count == 0 && na.box.volume() >= nb.box.volume());
        if (split_a)
            stack.insert(stack.end(), {{a + 1, b}, {na.first, b}});
        else
            stack.insert(stack.end(), {{a, b + 1}, {a, nb.first}});
    }
}

std::optional<RayHit> TriangleBvh::cast_ray(const Vec3& origin, const Vec3& direction, double max_t,
                                            int ignore_vertex) const
{
    std::optional<RayHit> best;
    if (nodes_.empty())
        return best;
    double best_t = max_t;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
        const int index = stack[--top];
        const Node& n = nodes_[index];
        if (!ray_hits_box(n.box, origin, direction, best_t))
            continue;
        if (n.count > 0)
        {
            for (int k = n.first; k < n.first + n.count; ++k)
            {
                const int t = order_[k];
                if (has_corner(triangles_[t], ignore_vertex))
                    continue;
                const auto c = corners(t);
                const auto hit = ray_triangle(origin, direction, c[0], c[1], c[2]);
                if (hit && *hit >= 0.0 && *hit <= best_t)
                {
                    best_t = *hit;
                    best = RayHit{*hit, t};
                }
            }
            continue;
        }
        stack[top++] = index + 1;
        stack[top++] = n.first;
    }
    return best;
}

NearestPoint TriangleBvh::nearest(const Vec3& p, double max_distance) const
{
    NearestPoint best;
    if (nodes_.empty())
        return best;
    double best_d2 = max_distance * max_distance;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
        const int index = stack[--top];
        const Node& n = nodes_[index];
        if (squared_distance(n.box, p) > best_d2)
            continue;
        if (n.count > 0)
        {
            for (int k = n.first; k < n.first + n.count; ++k)
            {
                const auto c = corners(order_[k]);
                const Vec3 q = closest_point_on_triangle(p, c[0], c[1], c[2]);
                const double d2 = (q - p).squaredNorm();
                if (best.triangle < 0 ? d2 <= best_d2 : d2 < best_d2)
                {
                    best_d2 = d2;
                    best = NearestPoint{order_[k], q, std::sqrt(d2)};
                }
            }
            continue;
        }
        // Nearer child last, so it is searched first.
        const int left = index + 1, right = n.first;
        const bool left_nearer = squared_distance(nodes_[left].box, p) <= squared_distance(nodes_[right].box, p);
        stack[top++] = left_nearer ? right : left;
        stack[top++] = left_nearer ? left : right;
    }
    return best;
}

bool TriangleBvh::intersects_segment(const Vec3& p, const Vec3& q, int ignore_vertex) const
{
    if (nodes_.empty())
        return false;
    Box3 box(p);
    box.extend(q);
    const Vec3 direction = q - p;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
        const int index = stack[--top];
        const Node& n = nodes_[index];
        if (!n.box.intersects(box) || !ray_hits_box(n.box, p, direction, 1.0))
            continue;
        if (n.count > 0)
        {
            for (int k = n.first; k < n.first + n.count; ++k)
            {
                const int t = order_[k];
                if (has_corner(triangles_[t], ignore_vertex))
                    continue;
                const auto c = corners(t);
                if (segment_intersects_triangle(p, q, c[0], c[1], c[2]))
                    return true;
            }
            continue;
        }
        stack[top++] = index + 1;
        stack[top++] = n.first;
    }
    return false;
}

std::vector<LineCrossing> TriangleBvh::x_line_crossings(double y, double z) const
{
    std::vector<LineCrossing> crossings;
    if (nodes_.empty())
        return crossings;
    const Vec2 query(y, z);
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
        const int index = stack[--top];
        const Node& n = nodes_[index];
        if (y < n.box.min().y() || y > n.box.max().y() || z < n.box.min().z() || z > n.box.max().z())
            continue;
        if (n.count == 0)
        {
            stack[top++] = index + 1;
            stack[top++] = n.first;
            continue;
        }
        for (int k = n.first; k < n.first + n.count; ++k)
        {
            const auto c = corners(order_[k]);
            std::array<Vec2, 3> q{Vec2(c[0].y(), c[0].z()), Vec2(c[1].y(), c[1].z()), Vec2(c[2].y(), c[2].z())};
            const double area = orient2d(q[0], q[1], q[2]);
            if (area == 0.0)
                continue;  // parallel to the line
            if (area < 0.0)
                std::swap(q[1], q[2]);  // the rule below is stated for counter-clockwise triangles
            // Inside, or on a left edge (going down) or top edge (horizontal, going left): the
            // point perturbed by (+ε, −ε²), the same for every triangle, is strictly inside.
            bool inside = true;
            for (int e = 0; e < 3 && inside; ++e)
            {
                const Vec2& from = q[e];
                const Vec2& to = q[(e + 1) % 3];
                const double side = orient2d(from, to, query);
                const Vec2 d = to - from;
                const bool top_left = d.y() < 0.0 || (d.y() == 0.0 && d.x() < 0.0);
                inside = side > 0.0 || (side == 0.0 && top_left);
            }
            if (!inside)
                continue;
            const Vec3 normal = (c[1] - c[0]).cross(c[2] - c[0]);
            const double x = c[0].x() - (normal.y() * (y - c[0].y()) + normal.z() * (z - c[0].z())) / normal.x();
            crossings.push_back({x, area > 0.0 ? 1 : -1});
        }
    }
    std::sort(crossings.begin(), crossings.end(),
              [](const LineCrossing& a, const LineCrossing& b) { return a.x < b.x; });
    return crossings;
}

// ---------------------------------------------------------------------------------------------
// PointTree

PointTree::PointTree(Positions points) : points_(std::move(points))
{
    const int n = static_cast<int>(points_.rows());
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    axis_.assign(n, 0);
    build(0, n);
}

void PointTree::build(int first, int count)
{
    if (count <= point_leaf_size)
        return;
    Box3 box;
    for (int k = first; k < first + count; ++k)
        box.extend(Vec3(points_.row(order_[k]).transpose()));
    int axis = 0;
    box.sizes().maxCoeff(&axis);
    const int mid = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                     [&](int a, int b) { return points_(a, axis) < points_(b, axis); });
    axis_[mid] = axis;
    build(first, mid - first);
    build(mid + 1, first + count - mid - 1);
}

int PointTree::nearest(const Vec3& p, int hint) const
{
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    if (hint >= 0)
    {
        best = hint;
        best_d2 = (points_.row(hint).transpose() - p).squaredNorm();
    }
    nearest(0, static_cast<int>(order_.size()), p, best, best_d2);
    return best;
}

void PointTree::nearest(int first, int count, const Vec3& p, int& best, double& best_d2) const
{
    auto consider = [&](int i) {
        const double d2 = (points_.row(i).transpose() - p).squaredNorm();
        if (d2 < best_d2 || (d2 == best_d2 && i < best))
        {
            best_d2 = d2;
            best = i;
        }
    };
    if (count <= point_leaf_size)
    {
        for (int k = first; k < first + count; ++k)
            consider(order_[k]);
        return;
    }
    const int mid = first + count / 2;
    const int axis = axis_[mid];
    consider(order_[mid]);
    const double diff = p[axis] - points_(order_[mid], axis);
    const int left_count = mid - first, right_count = first + count - mid - 1;
    if (diff < 0.0)
    {
        nearest(first, left_count, p, best, best_d2);
        if (diff * diff <= best_d2)
            nearest(mid + 1, right_count, p, best, best_d2);
    }
    else
    {
        nearest(mid + 1, right_count, p, best, best_d2);
        if (diff * diff <= best_d2)
            nearest(first, left_count, p, best, best_d2);
    }
}

void PointTree::within(const Vec3& p, double radius, std::vector<int>& out) const
{
    out.clear();
    within(0, static_cast<int>(order_.size()), p, radius * radius, out);
}

void PointTree::within(int first, int count, const Vec3& p, double r2, std::vector<int>& out) const
{
    auto consider = [&](int i) {
        if ((points_.row(i).transpose() - p).squaredNorm() <= r2)
            out.push_back(i);
    };
    if (count <= point_leaf_size)
    {
        for (int k = first; k < first + count; ++k)
            consider(order_[k]);
        return;
    }
    const int mid = first + count / 2;
    const int axis = axis_[mid];
    consider(order_[mid]);
    const double diff = p[axis] - points_(order_[mid], axis);
    if (diff <= 0.0 || diff * diff <= r2)
        within(first, mid - first, p, r2, out);
    if (diff >= 0.0 || diff * diff <= r2)
        within(mid + 1, first + count - mid - 1, p, r2, out);
}

}  // namespace lapdeform
