#include <lapdeform/shapes.h>

#include <lapdeform/errors.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace lapdeform {
namespace {

constexpr double pi = 3.14159265358979323846;

using Quad = std::array<int, 4>;
using Triangle = std::array<int, 3>;

// A polygon soup on plain index arrays. The generators work on these rather than on an OpenMesh
// mesh so that every vertex and face index is under our control (bit-for-bit determinism, groups
// carried per face) and the half-edge mesh is built once at the end.
struct QuadCage
{
    std::vector<Vec3> points;
    std::vector<Quad> quads;
    std::vector<int> group;  // per quad
};

struct TriangleSoup
{
    std::vector<Vec3> points;
    std::vector<Triangle> triangles;
    std::vector<int> group;  // per triangle
};

// Where a quad of `box_surface` sits: on the side normal to `axis` at its low or high end,
// cell (u, v) in the side's own coordinates (axes (axis+1)%3 and (axis+2)%3).
struct BoxCell
{
    int axis;
    bool high;
    int u;
    int v;
};

// t·b + (1−t)·a, written so that t = 0 and t = 1 give a and b exactly (the bar's end caps must
// lie exactly on x = 0 and x = length).
double lerp(double a, double b, double t)
{
    return a * (1.0 - t) + b * t;
}

std::vector<double> linspace(double a, double b, int n)
{
    std::vector<double> values(n);
    for (int i = 0; i < n; ++i)
        values[i] = lerp(a, b, double(i) / double(n - 1));
    return values;
}

// The surface of the axis-aligned box whose grid lines are `coords[0..2]`, as outward-oriented
// quads. Vertices are the surface grid points in lexicographic (i, j, k) order; quads are emitted
// side by side, each with its BoxCell in `cells`.
QuadCage box_surface(const std::array<std::vector<double>, 3>& coords, std::vector<BoxCell>& cells)
{
    const std::array<int, 3> n = {int(coords[0].size()) - 1, int(coords[1].size()) - 1,
                                  int(coords[2].size()) - 1};
    QuadCage cage;
    std::map<std::array<int, 3>, int> index;
    for (int i = 0; i <= n[0]; ++i)
        for (int j = 0; j <= n[1]; ++j)
            for (int k = 0; k <= n[2]; ++k)
            {
                const bool on_surface =
                    i == 0 || i == n[0] || j == 0 || j == n[1] || k == 0 || k == n[2];
                if (!on_surface)
                    continue;
                index[{i, j, k}] = int(cage.points.size());
                cage.points.emplace_back(coords[0][i], coords[1][j], coords[2][k]);
            }

    cells.clear();
    for (int axis = 0; axis < 3; ++axis)
    {
        const int b = (axis + 1) % 3;
        const int c = (axis + 2) % 3;
        for (const bool high : {false, true})
            for (int v = 0; v < n[c]; ++v)
                for (int u = 0; u < n[b]; ++u)
                {
                    auto at = [&](int du, int dv) {
                        std::array<int, 3> ijk;
                        ijk[axis] = high ? n[axis] : 0;
                        ijk[b] = u + du;
                        ijk[c] = v + dv;
                        return index.at(ijk);
                    };
                    // (u,v) → (u+1,v) → (u+1,v+1) turns counter-clockwise about e_b × e_c = e_axis,
                    // which is outward on the high side only.
                    Quad q = {at(0, 0), at(1, 0), at(1, 1), at(0, 1)};
                    if (!high)
                        std::swap(q[1], q[3]);
                    cage.quads.push_back(q);
                    cage.group.push_back(-1);
                    cells.push_back({axis, high, u, v});
                }
    }
    return cage;
}

// Extrudes quad `face`: its corners are mapped by p ↦ centre + M (p − c), with c the quad's
// centroid; the moved quad replaces `face` (so its index stays valid for further extrusions)
// and four side walls are appended. Walls and cap get `group`.
void extrude(QuadCage& cage, int face, const Vec3& centre, const Mat3& M, int group)
{
    const Quad old = cage.quads[face];
    Vec3 c = Vec3::Zero();
    for (int v : old)
        c += cage.points[v];
    c /= 4.0;

    Quad moved;
    for (int k = 0; k < 4; ++k)
    {
        moved[k] = int(cage.points.size());
        cage.points.push_back(centre + M * (cage.points[old[k]] - c));
    }
    cage.quads[face] = moved;
    cage.group[face] = group;
    for (int k = 0; k < 4; ++k)
    {
        const int l = (k + 1) % 4;
        // The wall reuses the old edge in the old face's direction: that face is gone, so the
        // wall takes its place next to the neighbour, and orientation stays consistent.
        cage.quads.push_back({old[k], old[l], moved[l], moved[k]});
        cage.group.push_back(group);
    }
}

// Splits each quad (a, b, c, d) along a–c, or along b–d when that diagonal is clearly shorter:
// the shorter diagonal gives the better triangles, and the 1% margin keeps rectangles (equal
// diagonals up to rounding) split all the same way.
TriangleSoup triangulate(const QuadCage& cage)
{
    TriangleSoup soup;
    soup.points = cage.points;
    for (std::size_t f = 0; f < cage.quads.size(); ++f)
    {
        const Quad& q = cage.quads[f];
        const double ac = (cage.points[q[2]] - cage.points[q[0]]).squaredNorm();
        const double bd = (cage.points[q[3]] - cage.points[q[1]]).squaredNorm();
        if (bd < 0.99 * 0.99 * ac)
        {
            soup.triangles.push_back({q[0], q[1], q[3]});
            soup.triangles.push_back({q[1], q[2], q[3]});
        }
        else
        {
            soup.triangles.push_back({q[0], q[1], q[2]});
            soup.triangles.push_back({q[0], q[2], q[3]});
        }
        soup.group.push_back(cage.group[f]);
        soup.group.push_back(cage.group[f]);
    }
    return soup;
}

// One 1-to-4 split of a closed triangle mesh, topology only. New vertex `n_points + e` sits on
// edge e; edges are numbered in order of first appearance while walking the triangles, and
// triangle (a, b, c) becomes (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca) in that order.
struct Refinement
{
    struct Edge
    {
        int a;
        int b;
        std::array<int, 2> opposite;  // the third corners of the two triangles at the edge
        int n_triangles;
    };
    std::vector<Edge> edges;
    std::vector<Triangle> triangles;
};

Refinement refine(int n_points, const std::vector<Triangle>& triangles)
{
    Refinement r;
    std::map<std::pair<int, int>, int> edge_of;
    auto edge = [&](int a, int b, int opposite) {
        const auto key = std::minmax(a, b);
        auto [it, inserted] = edge_of.try_emplace(key, int(r.edges.size()));
        if (inserted)
            r.edges.push_back({a, b, {opposite, -1}, 1});
        else
        {
            Refinement::Edge& e = r.edges[it->second];
            assert(e.n_triangles == 1 && "refine: an edge with more than two triangles");
            e.opposite[1] = opposite;
            e.n_triangles = 2;
        }
        return n_points + it->second;
    };
    for (const Triangle& t : triangles)
    {
        const int ab = edge(t[0], t[1], t[2]);
        const int bc = edge(t[1], t[2], t[0]);
        const int ca = edge(t[2], t[0], t[1]);
        r.triangles.push_back({t[0], ab, ca});
        r.triangles.push_back({ab, t[1], bc});
        r.triangles.push_back({ca, bc, t[2]});
        r.triangles.push_back({ab, bc, ca});
    }
    return r;
}

std::vector<int> repeat_each(const std::vector<int>& values, int times)
{
    std::vector<int> out;
    out.reserve(values.size() * times);
    for (int v : values)
        out.insert(out.end(), times, v);
    return out;
}

// Loop (1987) subdivision of a closed mesh; every triangle's four children keep its group.
TriangleSoup loop_subdivide(const TriangleSoup& in)
{
    const int n = int(in.points.size());
    const Refinement r = refine(n, in.triangles);

    TriangleSoup out;
    out.points.resize(n + r.edges.size());
    std::vector<Vec3> neighbour_sum(n, Vec3::Zero());
    std::vector<int> valence(n, 0);
    for (std::size_t e = 0; e < r.edges.size(); ++e)
    {
        const Refinement::Edge& edge = r.edges[e];
        assert(edge.n_triangles == 2 && "loop_subdivide: the mesh must be closed");
        const Vec3& p = in.points[edge.a];
        const Vec3& q = in.points[edge.b];
        out.points[n + e] = 3.0 / 8.0 * (p + q) +
                            1.0 / 8.0 * (in.points[edge.opposite[0]] + in.points[edge.opposite[1]]);
        neighbour_sum[edge.a] += q;
        neighbour_sum[edge.b] += p;
        ++valence[edge.a];
        ++valence[edge.b];
    }
    for (int v = 0; v < n; ++v)
    {
        const double k = valence[v];
        const double w = 3.0 / 8.0 + 1.0 / 4.0 * std::cos(2.0 * pi / k);
        const double beta = (5.0 / 8.0 - w * w) / k;
        out.points[v] = (1.0 - k * beta) * in.points[v] + beta * neighbour_sum[v];
    }
    out.triangles = r.triangles;
    out.group = repeat_each(in.group, 4);
    return out;
}

Mesh to_mesh(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles)
{
    Mesh mesh;
    mesh.reserve(points.size(), 3 * triangles.size() / 2, triangles.size());
    std::vector<Mesh::VertexHandle> vh;
    vh.reserve(points.size());
    for (const Vec3& p : points)
        vh.push_back(mesh.add_vertex(Mesh::Point(p.x(), p.y(), p.z())));
    for (const Triangle& t : triangles)
    {
        [[maybe_unused]] const auto f = mesh.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
        assert(f.is_valid() && "to_mesh: the generator produced a non-manifold face");
    }
    return mesh;
}

void require(bool condition, const std::string& message)
{
    if (!condition)
        throw InvalidInput(message);
}

Mat3 rotation_x(double degrees)
{
    return Eigen::AngleAxisd(degrees * pi / 180.0, Vec3::UnitX()).toRotationMatrix();
}

Mat3 scaling(double sx, double sy, double sz)
{
    return Vec3(sx, sy, sz).asDiagonal();
}

// The creature's groups, in the order of FaceGroups::names.
enum CreatureGroup
{
    Head,
    Neck,
    Body,
    LegFrontLeft,
    LegFrontRight,
    LegBackLeft,
    LegBackRight,
    Tail,
};

int find_cell(const std::vector<BoxCell>& cells, BoxCell wanted)
{
    for (std::size_t f = 0; f < cells.size(); ++f)
    {
        const BoxCell& c = cells[f];
        if (c.axis == wanted.axis && c.high == wanted.high && c.u == wanted.u && c.v == wanted.v)
            return int(f);
    }
    assert(false && "find_cell: no such cell");
    return -1;
}

// The coarse quad cage of the creature (y up, head towards +z, its left side at +x). The body is
// a box cut 3 × 1 × 3 so that the four bottom corner cells, the middle front cell and the middle
// back cell are separate faces to extrude legs, neck and tail from. The coordinates are chosen
// so that the Loop limit surface, which shrinks the cage, has the report's mesh's scale (its
// edits' pivots and offsets then mean the same on both).
QuadCage creature_cage()
{
    std::vector<BoxCell> cells;
    const std::vector<double> xs = {-58.0, -22.0, 22.0, 58.0};
    const std::vector<double> ys = {-40.0, 70.0};
    const std::vector<double> zs = {-150.0, -72.0, 62.0, 140.0};
    QuadCage cage = box_surface({xs, ys, zs}, cells);
    for (int& g : cage.group)
        g = Body;
    // A box subdivides into a brick with rounded edges; bevelling its four long edges (the
    // vertices on x = ±58) and arching the back makes it read as a torso.
    for (Vec3& p : cage.points)
    {
        if (std::abs(p.x()) == xs.back())
        {
            p.x() -= std::copysign(4.0, p.x());
            p.y() += p.y() > 0.0 ? -8.0 : 6.0;
        }
        else if (p.y() > 0.0)
            p.y() += 8.0;
    }

    // The box's bottom side is normal to y: its cells (u, v) run along z then x.
    struct Leg
    {
        int group;
        int x_cell;  // 2 is +x, the creature's left
        int z_cell;  // 2 is the front
        double knee_z;
        double paw_z;
    };
    const std::array<Leg, 4> legs = {{
        {LegFrontLeft, 2, 2, 108.0, 118.0},
        {LegFrontRight, 0, 2, 108.0, 118.0},
        {LegBackLeft, 2, 0, -125.0, -110.0},
        {LegBackRight, 0, 0, -125.0, -110.0},
    }};
    for (const Leg& leg : legs)
    {
        const int f = find_cell(cells, {1, false, leg.z_cell, leg.x_cell});
        const double x = leg.x_cell == 2 ? 40.0 : -40.0;
        extrude(cage, f, Vec3(x, -110.0, leg.knee_z), scaling(1.1, 1.0, 0.55), leg.group);
        extrude(cage, f, Vec3(x, -186.0, leg.paw_z), scaling(1.0, 1.0, 1.15), leg.group);
    }

    // Front and back sides are normal to z: cells (u, v) run along x then y.
    const int neck = find_cell(cells, {2, true, 1, 0});
    extrude(cage, neck, Vec3(0.0, 60.0, 172.0), scaling(0.9, 0.65, 1.0), Neck);
    extrude(cage, neck, Vec3(0.0, 80.0, 205.0), scaling(1.15, 1.0, 1.0), Head);
    extrude(cage, neck, Vec3(0.0, 62.0, 254.0), scaling(0.7, 0.6, 1.0), Head);

    const int tail = find_cell(cells, {2, false, 1, 0});
    extrude(cage, tail, Vec3(0.0, 40.0, -178.0), scaling(0.6, 0.4, 1.0), Tail);
    extrude(cage, tail, Vec3(0.0, 62.0, -210.0), rotation_x(25.0) * scaling(0.8, 0.55, 1.0), Tail);
    extrude(cage, tail, Vec3(0.0, 102.0, -238.0), 0.9 * rotation_x(40.0), Tail);
    extrude(cage, tail, Vec3(0.0, 150.0, -250.0), 0.85 * rotation_x(25.0), Tail);
    return cage;
}

// The bars' face groups, in `Shape::groups.names` order (no group: −1).
enum BarGroup
{
    NoBarGroup = -1,
    LeftEnd,
    RightEnd,
    Middle,
};

std::vector<std::string> bar_group_names() { return {"left_end", "right_end", "middle"}; }

// Whether band `band` of `bands` (cells along the length) touches the plane halfway along: one
// band when the plane cuts it, the two on either side when it is a ring of vertices.
bool in_middle_band(int band, int bands) { return band >= (bands - 1) / 2 && band <= bands / 2; }

}  // namespace

Shape make_bar(double length, double width, int segments, int segments_across)
{
    require(segments >= 2,
            "segments must be at least 2, got " + std::to_string(segments));
    require(segments_across >= 2, "segments_across must be at least 2, got " +
                                      std::to_string(segments_across));
    require(std::isfinite(length) && length > 0.0,
            "length must be positive and finite, got " + std::to_string(length));
    require(std::isfinite(width) && width > 0.0,
            "width must be positive and finite, got " + std::to_string(width));

    const std::vector<double> across = linspace(-0.5 * width, 0.5 * width, segments_across);
    std::vector<BoxCell> cells;
    QuadCage cage = box_surface({linspace(0.0, length, segments), across, across}, cells);

    const int bands = segments - 1;
    for (std::size_t f = 0; f < cells.size(); ++f)
    {
        const BoxCell& c = cells[f];
        if (c.axis == 0)
            cage.group[f] = c.high ? RightEnd : LeftEnd;
        else
        {
            // On the sides normal to z the x index is u (b = 0); normal to y, it is v (c = 0).
            const int band = c.axis == 2 ? c.u : c.v;
            if (in_middle_band(band, bands))
                cage.group[f] = Middle;
        }
    }
    const TriangleSoup soup = triangulate(cage);

    Shape shape;
    shape.mesh = to_mesh(soup.points, soup.triangles);
    shape.groups.names = bar_group_names();
    shape.groups.of_face = soup.group;
    return shape;
}

Shape make_round_bar(double length, double width, int segments, int sides)
{
    require(segments >= 2, "segments must be at least 2, got " + std::to_string(segments));
    require(sides >= 3, "sides must be at least 3, got " + std::to_string(sides));
    require(std::isfinite(length) && length > 0.0,
            "length must be positive and finite, got " + std::to_string(length));
    require(std::isfinite(width) && width > 0.0,
            "width must be positive and finite, got " + std::to_string(width));

    constexpr double kTwoPi = 2.0 * pi;
    const double radius = 0.5 * width;
    std::vector<Vec3> points;
    // A ring of `count` vertices at x, of radius r: its first index.
    const auto ring = [&](double x, double r, int count) {
        const int first = static_cast<int>(points.size());
        for (int k = 0; k < count; ++k)
        {
            const double angle = kTwoPi * k / count;
            points.emplace_back(x, r * std::cos(angle), r * std::sin(angle));
        }
        return first;
    };
    std::vector<Triangle> triangles;
    std::vector<int> group;
    // A triangle, turned so that its normal faces `out` (radial on the sides, ±x on the ends).
    const auto add = [&](int a, int b, int c, const Vec3& out, int g) {
        const Vec3 normal = (points[b] - points[a]).cross(points[c] - points[a]);
        triangles.push_back(normal.dot(out) >= 0.0 ? Triangle{a, b, c} : Triangle{a, c, b});
        group.push_back(g);
    };

    std::vector<int> lateral(segments);
    for (int i = 0; i < segments; ++i)
        lateral[i] = ring(length * i / (segments - 1), radius, sides);
    const int bands = segments - 1;
    for (int i = 0; i < bands; ++i)
        for (int k = 0; k < sides; ++k)
        {
            const int a = lateral[i] + k, b = lateral[i] + (k + 1) % sides;
            const int c = lateral[i + 1] + (k + 1) % sides, d = lateral[i + 1] + k;
            const double angle = kTwoPi * (k + 0.5) / sides;
            const Vec3 out(0.0, std::cos(angle), std::sin(angle));
            const int g = in_middle_band(i, bands) ? Middle : NoBarGroup;
            add(a, b, c, out, g);
            add(a, c, d, out, g);
        }

    // Each end: rings zipped to the next smaller one by angle, the innermost fanned to the centre.
    const int m = std::max(1, static_cast<int>(std::lround(sides / kTwoPi)));
    for (const bool right : {false, true})
    {
        const double x = right ? length : 0.0;
        const Vec3 out(right ? 1.0 : -1.0, 0.0, 0.0);
        const int g = right ? RightEnd : LeftEnd;
        int outer = right ? lateral.back() : lateral.front(), outer_count = sides;
        for (int j = m - 1; j >= 1; --j)
        {
            const int count = std::max(3, static_cast<int>(std::lround(static_cast<double>(sides) * j / m)));
            const int inner = ring(x, radius * j / m, count);
            int a = 0, b = 0;
            while (a < outer_count || b < count)
            {
                // Advance on the ring whose next vertex comes first by angle.
                const bool step_outer =
                    b == count || (a < outer_count && (a + 1.0) / outer_count <= (b + 1.0) / count);
                const int pa = outer + a % outer_count, pb = inner + b % count;
                if (step_outer)
                {
                    add(pa, outer + (a + 1) % outer_count, pb, out, g);
                    ++a;
                }
                else
                {
                    add(pa, inner + (b + 1) % count, pb, out, g);
                    ++b;
                }
            }
            outer = inner;
            outer_count = count;
        }
        const int centre = static_cast<int>(points.size());
        points.emplace_back(x, 0.0, 0.0);
        for (int k = 0; k < outer_count; ++k)
            add(outer + k, outer + (k + 1) % outer_count, centre, out, g);
    }

    Shape shape;
    shape.mesh = to_mesh(points, triangles);
    shape.groups.names = bar_group_names();
    shape.groups.of_face = group;
    return shape;
}

Mesh make_icosphere(int subdivisions)
{
    require(subdivisions >= 0 && subdivisions <= 10,
            "subdivisions must be in [0, 10], got " + std::to_string(subdivisions));

    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vec3> points = {
        {-1.0, t, 0.0}, {1.0, t, 0.0}, {-1.0, -t, 0.0}, {1.0, -t, 0.0},
        {0.0, -1.0, t}, {0.0, 1.0, t}, {0.0, -1.0, -t}, {0.0, 1.0, -t},
        {t, 0.0, -1.0}, {t, 0.0, 1.0}, {-t, 0.0, -1.0}, {-t, 0.0, 1.0},
    };
    for (Vec3& p : points)
        p.normalize();
    std::vector<Triangle> triangles = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1},
    };

    for (int level = 0; level < subdivisions; ++level)
    {
        const Refinement r = refine(int(points.size()), triangles);
        for (const Refinement::Edge& e : r.edges)
            points.push_back((points[e.a] + points[e.b]).normalized());
        triangles = r.triangles;
    }
    return to_mesh(points, triangles);
}

Mesh make_grid(int nx, int ny, double h)
{
    require(nx >= 1 && ny >= 1, "nx and ny must be at least 1, got " +
                                    std::to_string(nx) + " by " + std::to_string(ny));
    require(std::isfinite(h) && h > 0.0,
            "h must be positive and finite, got " + std::to_string(h));

    std::vector<Vec3> points;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
            points.emplace_back(i * h, j * h, 0.0);
    std::vector<Triangle> triangles;
    auto at = [nx](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
        {
            triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return to_mesh(points, triangles);
}

Shape make_creature()
{
    TriangleSoup soup = triangulate(creature_cage());
    for (int level = 0; level < 3; ++level)
        soup = loop_subdivide(soup);

    // Faces are listed group by group, in the order of `names`: an OBJ written from the shape then
    // has one `g` statement per group and reads back with the same group indices.
    std::vector<int> order(soup.triangles.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return soup.group[a] < soup.group[b]; });
    std::vector<Triangle> triangles;
    std::vector<int> groups;
    for (int t : order)
    {
        triangles.push_back(soup.triangles[t]);
        groups.push_back(soup.group[t]);
    }

    Shape shape;
    shape.mesh = to_mesh(soup.points, triangles);
    shape.groups.names = {"head",          "neck",         "body",          "leg_front_left",
                          "leg_front_right", "leg_back_left", "leg_back_right", "tail"};
    shape.groups.of_face = groups;
    return shape;
}

}  // namespace lapdeform
