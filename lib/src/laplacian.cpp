#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cassert>
#include <functional>
#include <cmath>
#include <string>

namespace lapdeform {

bool is_degenerate_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, double tolerance)
{
    const double longest = std::max({(p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(),
                                     (p0 - p2).squaredNorm()});
    const double twice_area = (p1 - p0).cross(p2 - p0).norm();
    // `!(a > b)` rather than `a <= b`, so that NaN coordinates count as degenerate.
    return !(twice_area > tolerance * longest);
}

std::array<double, 3> corner_cotangents(const Vec3& p0, const Vec3& p1, const Vec3& p2)
{
    const auto cot = [](const Vec3& u, const Vec3& v) { return u.dot(v) / u.cross(v).norm(); };
    return {cot(p1 - p0, p2 - p0), cot(p2 - p1, p0 - p1), cot(p0 - p2, p1 - p2)};
}

double half_angle_tangent(const Vec3& center, const Vec3& a, const Vec3& b)
{
    const Vec3 u = a - center;
    const Vec3 v = b - center;
    // tan(θ/2) = sin θ / (1 + cos θ), multiplied through by ‖u‖‖v‖: stable for all θ < π.
    return u.cross(v).norm() / (u.norm() * v.norm() + u.dot(v));
}

double mean_value_half_weight(const Vec3& p_i, const Vec3& p_j, const Vec3& p_k)
{
    return half_angle_tangent(p_i, p_j, p_k) / (p_j - p_i).norm();
}

double mean_value_weight(const Vec3& p_i, const Vec3& p_j, const Vec3& p_prev, const Vec3& p_next)
{
    return mean_value_half_weight(p_i, p_j, p_prev) + mean_value_half_weight(p_i, p_j, p_next);
}

namespace {

// 4·area of the triangle with side lengths a, b, c (Heron in Kahan's stable ordering: sorted
// x ≥ y ≥ z, 16·area² = (x+(y+z))(z−(x−y))(z+(x−y))(x+(y−z))). Lengths that miss the triangle
// inequality by rounding (a collinear triangle) give 0, so its 180° corner has cot = −∞.
double four_area_from_lengths(double a, double b, double c)
{
    std::array<double, 3> s{a, b, c};
    std::sort(s.begin(), s.end(), std::greater<>());
    const double x = s[0], y = s[1], z = s[2];
    return std::sqrt(std::max(0.0, (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z))));
}

}  // namespace

std::array<double, 3> corner_cotangents_from_lengths(double a, double b, double c)
{
    const double four_area = four_area_from_lengths(a, b, c);
    return {(b * b + c * c - a * a) / four_area, (c * c + a * a - b * b) / four_area,
            (a * a + b * b - c * c) / four_area};
}

namespace {

// The intrinsic Delaunay triangulation of a mesh's metric: a copy of its connectivity with edge
// lengths, flipped until every interior edge's cotangent weight is non-negative.
struct IntrinsicTriangulation
{
    Mesh mesh;                   // connectivity only: its points are not the geometry
    std::vector<double> length;  // per edge
    int flips = 0;
};

// The corner cotangents of face `f` from edge lengths, corner k at from_vertex(h[k]).
std::array<double, 3> face_cotangents(const IntrinsicTriangulation& t,
                                      const std::array<Mesh::HalfedgeHandle, 3>& h)
{
    // Corner k is opposite the edge of h[k+1].
    const auto len = [&](Mesh::HalfedgeHandle e) { return t.length[t.mesh.edge_handle(e).idx()]; };
    return corner_cotangents_from_lengths(len(h[1]), len(h[2]), len(h[0]));
}

std::array<Mesh::HalfedgeHandle, 3> face_halfedges(const Mesh& mesh, Mesh::HalfedgeHandle h0)
{
    const auto h1 = mesh.next_halfedge_handle(h0);
    return {h0, h1, mesh.next_halfedge_handle(h1)};
}

// ½ (cot α + cot β) of an interior edge, from lengths.
double edge_cotangent_weight(const IntrinsicTriangulation& t, Mesh::EdgeHandle e)
{
    double w = 0.0;
    for (int side = 0; side < 2; ++side)
    {
        const auto h = t.mesh.halfedge_handle(e, side);
        if (t.mesh.is_boundary(h))
            continue;
        // The corner opposite h is the one at from_vertex(prev(h)) = corner 2 of h's face.
        w += 0.5 * face_cotangents(t, face_halfedges(t.mesh, h))[2];
    }
    return w;
}

// The length of the other diagonal of the two triangles on interior edge e, laid out flat.
double flipped_length(const IntrinsicTriangulation& t, Mesh::EdgeHandle e)
{
    const auto h = t.mesh.halfedge_handle(e, 0);
    const auto o = t.mesh.opposite_halfedge_handle(h);
    const auto len = [&](Mesh::HalfedgeHandle x) { return t.length[t.mesh.edge_handle(x).idx()]; };
    // i → j along h; k opposite h, l opposite o. i at the origin, j on the +x axis.
    const double ij = len(h);
    const double jk = len(t.mesh.next_halfedge_handle(h)), ki = len(t.mesh.prev_halfedge_handle(h));
    const double il = len(t.mesh.next_halfedge_handle(o)), lj = len(t.mesh.prev_halfedge_handle(o));
    const auto apex = [ij](double from_i, double from_j, double side) {
        const double x = (from_i * from_i - from_j * from_j + ij * ij) / (2.0 * ij);
        return Eigen::Vector2d(x, side * std::sqrt(std::max(0.0, from_i * from_i - x * x)));
    };
    return (apex(ki, jk, 1.0) - apex(il, lj, -1.0)).norm();
}

IntrinsicTriangulation intrinsic_delaunay(const Mesh& mesh)
{
    IntrinsicTriangulation t{mesh, std::vector<double>(mesh.n_edges()), 0};
    for (auto e : mesh.edges())
        t.length[e.idx()] = (point(mesh, e.v0()) - point(mesh, e.v1())).norm();
    std::vector<int> queue;
    std::vector<char> queued(mesh.n_edges(), 1);
    for (auto e : mesh.edges())
        queue.push_back(e.idx());
    // Each flip lowers the Dirichlet energy of the triangulation, so the loop ends; the cap only
    // guards against rounding cycling between two nearly cocircular configurations.
    const long long cap = 100LL * static_cast<long long>(mesh.n_edges()) + 1000;
    for (long long step = 0; !queue.empty() && step < cap; ++step)
    {
        const Mesh::EdgeHandle e(queue.back());
        queue.pop_back();
        queued[e.idx()] = 0;
        if (t.mesh.is_boundary(e) || !(edge_cotangent_weight(t, e) < 0.0) || !t.mesh.is_flip_ok(e))
            continue;
        const double flipped = flipped_length(t, e);
        const auto h = t.mesh.halfedge_handle(e, 0);
        const auto o = t.mesh.opposite_halfedge_handle(h);
        const std::array<Mesh::HalfedgeHandle, 4> around{
            t.mesh.next_halfedge_handle(h), t.mesh.prev_halfedge_handle(h),
            t.mesh.next_halfedge_handle(o), t.mesh.prev_halfedge_handle(o)};
        t.mesh.flip(e);
        t.length[e.idx()] = flipped;
        ++t.flips;
        for (auto x : around)
        {
            const int idx = t.mesh.edge_handle(x).idx();
            if (!queued[idx])
            {
                queued[idx] = 1;
                queue.push_back(idx);
            }
        }
    }
    return t;
}

// Directed weights w[h] of every halfedge h = (i → j): the weight of j in the row of i.
struct HalfedgeWeights
{
    std::vector<double> w;
    int degenerate_triangles = 0;
    int negative_weights = 0;
};

HalfedgeWeights halfedge_weights(const Mesh& mesh, const LaplacianOptions& options)
{
    HalfedgeWeights result;
    result.w.assign(mesh.n_halfedges(), 0.0);
    if (options.weighting == Weighting::Uniform)
    {
        for (auto h : mesh.halfedges())
            result.w[h.idx()] = 1.0;
        return result;
    }

    for (auto f : mesh.faces())
    {
        // The three halfedges of f, h[k] pointing from corner k to corner k+1.
        std::array<Mesh::HalfedgeHandle, 3> h;
        std::array<Vec3, 3> p;
        h[0] = mesh.halfedge_handle(f);
        h[1] = mesh.next_halfedge_handle(h[0]);
        h[2] = mesh.next_halfedge_handle(h[1]);
        for (int k = 0; k < 3; ++k)
            p[k] = point(mesh, mesh.from_vertex_handle(h[k]));

        if (is_degenerate_triangle(p[0], p[1], p[2], options.degenerate_tolerance))
        {
            if (options.degenerate == DegenerateTriangles::Error)
                throw InvalidInput("triangle " + std::to_string(f.idx()) +
                                   " is degenerate (vertices " +
                                   std::to_string(mesh.from_vertex_handle(h[0]).idx()) + ", " +
                                   std::to_string(mesh.from_vertex_handle(h[1]).idx()) + ", " +
                                   std::to_string(mesh.from_vertex_handle(h[2]).idx()) + ")");
            ++result.degenerate_triangles;
            continue;
        }

        if (options.weighting == Weighting::Cotangent)
        {
            // Corner k is opposite the edge of h[k+1]; its half-cotangent goes to both directions.
            const auto cot = corner_cotangents(p[0], p[1], p[2]);
            for (int k = 0; k < 3; ++k)
            {
                const auto e = h[(k + 1) % 3];
                result.w[e.idx()] += 0.5 * cot[k];
                result.w[mesh.opposite_halfedge_handle(e).idx()] += 0.5 * cot[k];
            }
        }
        else
        {
            // Mean value: halfedge k (i → j) gets the half-angle share of corner i, and the
            // reversed halfedge j → i gets the share of corner j.
            for (int k = 0; k < 3; ++k)
            {
                const Vec3& pi = p[k];
                const Vec3& pj = p[(k + 1) % 3];
                const Vec3& pk = p[(k + 2) % 3];
                result.w[h[k].idx()] += mean_value_half_weight(pi, pj, pk);
                result.w[mesh.opposite_halfedge_handle(h[k]).idx()] +=
                    mean_value_half_weight(pj, pi, pk);
            }
        }
    }

    if (options.weighting == Weighting::Cotangent)
    {
        for (auto e : mesh.edges())
        {
            const int h0 = e.h0().idx();
            const int h1 = e.h1().idx();
            if (result.w[h0] < 0.0)
            {
                ++result.negative_weights;
                if (options.clamp_negative)
                    result.w[h0] = result.w[h1] = 0.0;
            }
        }
    }
    return result;
}

// Cotangent weights of the intrinsic triangulation, from its lengths; negative weights left by
// skipped flips are clamped.
HalfedgeWeights intrinsic_weights(const IntrinsicTriangulation& t, const LaplacianOptions& options)
{
    HalfedgeWeights result;
    result.w.assign(t.mesh.n_halfedges(), 0.0);
    for (auto f : t.mesh.faces())
    {
        const auto h = face_halfedges(t.mesh, t.mesh.halfedge_handle(f));
        const double a = t.length[t.mesh.edge_handle(h[1]).idx()];
        const double b = t.length[t.mesh.edge_handle(h[2]).idx()];
        const double c = t.length[t.mesh.edge_handle(h[0]).idx()];
        const double longest = std::max({a, b, c});
        // The test of is_degenerate_triangle, 2·area ≤ tolerance · longest², on lengths.
        const bool degenerate = !(0.5 * four_area_from_lengths(a, b, c) >
                                  options.degenerate_tolerance * longest * longest);
        if (degenerate)
        {
            if (options.degenerate == DegenerateTriangles::Error)
                throw InvalidInput("intrinsic triangle " + std::to_string(f.idx()) +
                                   " is degenerate");
            ++result.degenerate_triangles;
            continue;
        }
        const auto cot = face_cotangents(t, h);
        for (int k = 0; k < 3; ++k)
        {
            const auto e = h[(k + 1) % 3];
            result.w[e.idx()] += 0.5 * cot[k];
            result.w[t.mesh.opposite_halfedge_handle(e).idx()] += 0.5 * cot[k];
        }
    }
    for (auto e : t.mesh.edges())
        if (result.w[e.h0().idx()] < 0.0)
        {
            ++result.negative_weights;
            result.w[e.h0().idx()] = result.w[e.h1().idx()] = 0.0;
        }
    return result;
}

LaplacianMatrix assemble(const Mesh& connectivity, const HalfedgeWeights& weights,
                         Normalization normalization)
{
    const auto& w = weights.w;
    LaplacianMatrix result;
    result.degenerate_triangles = weights.degenerate_triangles;
    result.negative_weights = weights.negative_weights;

    // The compressed arrays are filled in place: the pattern is symmetric, so column j holds
    // the diagonal and one row per halfedge into j, and the rows, visited in ascending order,
    // fill every column sorted. OpenMesh keeps one halfedge per ordered pair of vertices.
    const int n = static_cast<int>(connectivity.n_vertices());
    auto& L = result.L;
    L.resize(n, n);
    L.resizeNonZeros(static_cast<Eigen::Index>(n + connectivity.n_halfedges()));
    int* const outer = L.outerIndexPtr();
    int* const row = L.innerIndexPtr();
    double* const value = L.valuePtr();
    std::vector<int> next(n, 0);  // per column: its entries, then its next free slot
    for (auto v : connectivity.vertices())  // a deleted vertex's column stays empty
        next[v.idx()] = 1;
    for (auto h : connectivity.halfedges())
        ++next[h.to().idx()];
    for (int j = 0; j < n; ++j)
    {
        outer[j + 1] = outer[j] + next[j];
        next[j] = outer[j];
    }
    const auto append = [&](int i, int j, double x) {
        row[next[j]] = i;
        value[next[j]++] = x;
    };
    for (auto v : connectivity.vertices())
    {
        double sum = 0.0;
        for (auto h : v.outgoing_halfedges())
            sum += w[h.idx()];
        const bool zero_row = !(sum != 0.0);
        if (zero_row)
            result.zero_rows.push_back(v.idx());
        const double scale = zero_row ? 0.0 : normalization == Normalization::Row ? 1.0 / sum : 1.0;
        append(v.idx(), v.idx(), scale * sum);
        for (auto h : v.outgoing_halfedges())
            append(v.idx(), h.to().idx(), -scale * w[h.idx()]);
    }
    for (int j = 0; j < n; ++j)
        assert(next[j] == outer[j + 1]);  // every halfedge met once, from its first vertex
    return result;
}

}  // namespace

LaplacianMatrix laplacian_matrix(const Mesh& mesh, const LaplacianOptions& options)
{
    if (options.weighting != Weighting::IntrinsicDelaunay)
        return assemble(mesh, halfedge_weights(mesh, options), options.normalization);
    const IntrinsicTriangulation t = intrinsic_delaunay(mesh);
    LaplacianMatrix result = assemble(t.mesh, intrinsic_weights(t, options), options.normalization);
    result.flips = t.flips;
    return result;
}

}  // namespace lapdeform
