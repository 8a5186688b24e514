#include <lapdeform/bvh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>

#include <nanoflann.hpp>

namespace lapdeform {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int leaf_size = 4;       // triangles per BVH leaf
constexpr int point_leaf_size = 10; // points searched by brute force in a k-d leaf (nanoflann's default)

using Vec2 = Eigen::Vector2d;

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

namespace {

// The right child is opened first (the order every query but `nearest` keeps, and on which the
// ties and first hits of the answers depend).
constexpr auto right_first = [](const Box3&, const Box3&) { return false; };

// The depth-first walk every single-tree query makes over `nodes` (a TriangleBvh's). A node is
// opened when `enter(box)` holds; of an inner node's children the left one is opened first when
// `left_first(left box, right box)` holds; a leaf's triangles go to `visit(t)` in `order`, which
// returns true to end the walk. \return whether `visit` ended it.
template <class Node, class Enter, class LeftFirst, class Visit>
bool walk(const std::vector<Node>& nodes, const std::vector<int>& order, const Enter& enter,
          const LeftFirst& left_first, const Visit& visit)
{
    if (nodes.empty())
        return false;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
        const int index = stack[--top];
        const Node& n = nodes[index];
        if (!enter(n.box))
            continue;
        if (n.count > 0)
        {
            for (int k = n.first; k < n.first + n.count; ++k)
                if (visit(order[k]))
                    return true;
            continue;
        }
        const int left = index + 1, right = n.first;
        const bool open_left = left_first(nodes[left].box, nodes[right].box);
        stack[top++] = open_left ? right : left;  // the last pushed is opened first
        stack[top++] = open_left ? left : right;
    }
    return false;
}

}  // namespace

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
    walk(
        nodes_, order_, [&](const Box3& node) { return node.intersects(box); }, right_first,
        [&](int t) {
            if (boxes_[t].intersects(box))
                out.push_back(t);
            return false;
        });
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
    double best_t = max_t;
    walk(
        nodes_, order_, [&](const Box3& box) { return ray_hits_box(box, origin, direction, best_t); },
        right_first,
        [&](int t) {
            if (has_corner(triangles_[t], ignore_vertex))
                return false;
            const auto c = corners(t);
            const auto hit = ray_triangle(origin, direction, c[0], c[1], c[2]);
            if (hit && *hit >= 0.0 && *hit <= best_t)
            {
                best_t = *hit;
                best = RayHit{*hit, t};
            }
            return false;
        });
    return best;
}

NearestPoint TriangleBvh::nearest(const Vec3& p, double max_distance) const
{
    NearestPoint best;
    double best_d2 = max_distance * max_distance;
    // The nearer child first (the left one on a tie), so that the far one is mostly pruned.
    walk(
        nodes_, order_, [&](const Box3& box) { return !(squared_distance(box, p) > best_d2); },
        [&](const Box3& left, const Box3& right)
        { return squared_distance(left, p) <= squared_distance(right, p); },
        [&](int t) {
            const auto c = corners(t);
            const Vec3 q = closest_point_on_triangle(p, c[0], c[1], c[2]);
            const double d2 = (q - p).squaredNorm();
            if (best.triangle < 0 ? d2 <= best_d2 : d2 < best_d2)
            {
                best_d2 = d2;
                best = NearestPoint{t, q, std::sqrt(d2)};
            }
            return false;
        });
    return best;
}

bool TriangleBvh::intersects_segment(const Vec3& p, const Vec3& q, int ignore_vertex) const
{
    Box3 box(p);
    box.extend(q);
    const Vec3 direction = q - p;
    return walk(
        nodes_, order_,
        [&](const Box3& node) { return node.intersects(box) && ray_hits_box(node, p, direction, 1.0); },
        right_first,
        [&](int t) {
            if (has_corner(triangles_[t], ignore_vertex))
                return false;
            const auto c = corners(t);
            return segment_intersects_triangle(p, q, c[0], c[1], c[2]);
        });
}

std::vector<LineCrossing> TriangleBvh::x_line_crossings(double y, double z) const
{
    std::vector<LineCrossing> crossings;
    const Vec2 query(y, z);
    const auto line_meets = [&](const Box3& box) {
        return !(y < box.min().y() || y > box.max().y() || z < box.min().z() || z > box.max().z());
    };
    walk(nodes_, order_, line_meets, right_first, [&](int t) {
        const auto c = corners(t);
        std::array<Vec2, 3> q{Vec2(c[0].y(), c[0].z()), Vec2(c[1].y(), c[1].z()), Vec2(c[2].y(), c[2].z())};
        const int area = orient2d(q[0], q[1], q[2]);
        if (area == 0)
            return false;  // parallel to the line
        if (area < 0)
            std::swap(q[1], q[2]);  // the rule below is stated for counter-clockwise triangles
        // Inside, or on a left edge (going down) or top edge (horizontal, going left): the
        // point perturbed by (+ε, −ε²), the same for every triangle, is strictly inside.
        bool inside = true;
        for (int e = 0; e < 3 && inside; ++e)
        {
            const Vec2& from = q[e];
            const Vec2& to = q[(e + 1) % 3];
            const int side = orient2d(from, to, query);
            const Vec2 d = to - from;
            const bool top_left = d.y() < 0.0 || (d.y() == 0.0 && d.x() < 0.0);
            inside = side > 0 || (side == 0 && top_left);
        }
        if (inside)
        {
            const Vec3 normal = (c[1] - c[0]).cross(c[2] - c[0]);
            const double x = c[0].x() - (normal.y() * (y - c[0].y()) + normal.z() * (z - c[0].z())) / normal.x();
            crossings.push_back({x, area});
        }
        return false;
    });
    std::sort(crossings.begin(), crossings.end(),
              [](const LineCrossing& a, const LineCrossing& b) { return a.x < b.x; });
    return crossings;
}

// ---------------------------------------------------------------------------------------------
// PointTree: nanoflann's k-d tree, with the distance and tie rule of the header applied by our
// own metric and result sets, so that the answers do not depend on how nanoflann orders or
// prunes its search.

namespace {

double squared_distance(const Positions& points, int i, const double* p)
{
    const double dx = p[0] - points(i, 0), dy = p[1] - points(i, 1), dz = p[2] - points(i, 2);
    return dx * dx + dy * dy + dz * dz;
}

struct PointSource
{
    Positions points;
    std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(points.rows()); }
    double kdtree_get_pt(int i, std::size_t axis) const
    {
        return points(i, static_cast<Eigen::Index>(axis));
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const
    {
        return false;
    }
};

// nanoflann's metric interface, computing the distance exactly as `squared_distance`.
struct Metric
{
    using ElementType = double;
    using DistanceType = double;
    const PointSource& source;
    explicit Metric(const PointSource& s) : source(s) {}
    double evalMetric(const double* p, int i, std::size_t) const
    {
        return squared_distance(source.points, i, p);
    }
    double accum_dist(double a, double b, std::size_t) const { return (a - b) * (a - b); }
};

// nanoflann visits a leaf's point only when its distance is below the result set's bound and
// prunes a cell whose lower distance bound, summed incrementally in double, exceeds it. The
// bound is therefore a little above the exact one: a point at exactly the bound (a tie, or the
// closed ball's surface) is visited, and the rounding of the cells' bounds (a few units in the
// last place) prunes nothing within it; the result sets then decide exactly.
double search_bound(double d2)
{
    constexpr double slack = 1e-10;
    return d2 * (1.0 + slack) + std::numeric_limits<double>::denorm_min();
}

class NearestResult
{
  public:
    NearestResult(int best, double best_d2)
        : best_(best), best_d2_(best_d2), bound_(search_bound(best_d2))
    {
    }
    bool addPoint(double d2, int i)
    {
        if (d2 < best_d2_ || (d2 == best_d2_ && i < best_))
        {
            best_ = i;
            best_d2_ = d2;
            bound_ = search_bound(d2);
        }
        return true;
    }
    double worstDist() const { return bound_; }
    bool full() const { return true; }
    int best() const { return best_; }

  private:
    int best_;
    double best_d2_, bound_;
};

class WithinResult
{
  public:
    WithinResult(double r2, std::vector<int>& out)
        : r2_(r2), bound_(search_bound(r2)), out_(out)
    {
    }
    bool addPoint(double d2, int i)
    {
        if (d2 <= r2_)
            out_.push_back(i);
        return true;
    }
    double worstDist() const { return bound_; }
    bool full() const { return true; }

  private:
    double r2_, bound_;
    std::vector<int>& out_;
};

}  // namespace

struct PointTree::Index
{
    explicit Index(Positions points)
        : source{std::move(points)},
          tree(3, source, nanoflann::KDTreeSingleIndexAdaptorParams(point_leaf_size))
    {
    }
    PointSource source;
    nanoflann::KDTreeSingleIndexAdaptor<Metric, PointSource, 3, int> tree;
};

PointTree::PointTree() : PointTree(Positions(0, 3)) {}

PointTree::PointTree(Positions points) : index_(std::make_unique<Index>(std::move(points))) {}

PointTree::~PointTree() = default;
PointTree::PointTree(PointTree&&) noexcept = default;
PointTree& PointTree::operator=(PointTree&&) noexcept = default;

const Positions& PointTree::points() const { return index_->source.points; }

int PointTree::nearest(const Vec3& p, int hint) const
{
    const Positions& points = index_->source.points;
    if (points.rows() == 0)
        return -1;
    const int start = hint >= 0 ? hint : 0;
    NearestResult result(start, squared_distance(points, start, p.data()));
    index_->tree.findNeighbors(result, p.data(), nanoflann::SearchParams());
    return result.best();
}

void PointTree::within(const Vec3& p, double radius, std::vector<int>& out) const
{
    out.clear();
    if (index_->source.points.rows() == 0)
        return;
    WithinResult result(radius * radius, out);
    index_->tree.findNeighbors(result, p.data(), nanoflann::SearchParams());
    std::sort(out.begin(), out.end());
}

}  // namespace lapdeform
