// Control curves: the screen plane, curves from ids, waypoints and strokes, visibility, and
// which curve vertex every mesh vertex follows.

#include "detail/curve_labels.h"
#include "detail/parse_finite.h"
#include "detail/shortest_paths.h"

#include <lapdeform/bvh.h>
#include <lapdeform/camera.h>
#include <lapdeform/curve.h>
#include <lapdeform/errors.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

namespace lapdeform {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// At most this many samples of a stroke (a thin pick): beyond, the step grows with the stroke.
constexpr double kMaxStrokeSamples = 1e6;

void check_vertex(const Mesh& mesh, int i, const char* what)
{
    if (i < 0 || i >= static_cast<int>(mesh.n_vertices()))
        throw InvalidInput(std::string(what) + " vertex " + std::to_string(i) +
                           " out of range (" + std::to_string(mesh.n_vertices()) + " vertices)");
}

bool adjacent(const Mesh& mesh, int i, int j)
{
    for (const Mesh::VertexHandle v : mesh.vv_range(Mesh::VertexHandle(i)))
        if (v.idx() == j)
            return true;
    return false;
}

// Whether vertex i, at row i of the positions `x` the BVH holds, is visible in `view`: the ray
// from it towards the camera meets no triangle but its own.
bool sees_camera(const TriangleBvh& bvh, const Positions& x, int i, const ScreenPlane& view)
{
    return !bvh.cast_ray(x.row(i).transpose(), view.towards, kInfinity, i);
}

}  // namespace

ScreenPlane ScreenPlane::from_view(double azimuth, double elevation)
{
    const Mat3 axes = view_rotation(View{azimuth, elevation});
    ScreenPlane plane;
    plane.right = axes.row(0).transpose();
    plane.up = axes.row(1).transpose();
    plane.towards = axes.row(2).transpose();
    return plane;
}

ScreenPlane parse_screen_plane(std::string_view text)
{
    const View view = parse_view(text);
    return ScreenPlane::from_view(view.azimuth, view.elevation);
}

namespace {

// Calls `token(text, line)` for every white-space separated token outside `#` comments and
// `end_line(line)` after each line.
template <class Token, class EndLine>
void for_each_token(std::istream& in, Token&& token, EndLine&& end_line)
{
    std::string text;
    for (int line = 1; std::getline(in, text); ++line)
    {
        if (const std::size_t hash = text.find('#'); hash != std::string::npos)
            text.erase(hash);
        std::istringstream words(text);
        std::string word;
        while (words >> word)
            token(std::string_view(word), line);
        end_line(line);
    }
}

std::string at(std::string_view source, int line)
{
    return std::string(source) + ":" + std::to_string(line) + ": ";
}

}  // namespace

Polyline read_polyline(std::istream& in, std::string_view source)
{
    std::vector<double> values;
    std::vector<double> point;
    Eigen::Index columns = 0;
    for_each_token(
        in,
        [&](std::string_view word, int line)
        {
            double v = 0.0;
            if (!detail::parse_finite(word, v))
                throw InvalidInput(at(source, line) + quote(word) + " is not a finite number");
            point.push_back(v);
        },
        [&](int line)
        {
            if (point.empty())
                return;
            const auto n = static_cast<Eigen::Index>(point.size());
            if (n != 2 && n != 3)
                throw InvalidInput(at(source, line) + "a point has 2 or 3 coordinates, this one " +
                                   std::to_string(n));
            if (columns != 0 && n != columns)
                throw InvalidInput(at(source, line) + "a point of " + std::to_string(n) +
                                   " coordinates after points of " + std::to_string(columns));
            columns = n;
            values.insert(values.end(), point.begin(), point.end());
            point.clear();
        });
    const Eigen::Index rows = columns == 0 ? 0 : static_cast<Eigen::Index>(values.size()) / columns;
    if (rows < 2)
        throw InvalidInput(std::string(source) + ": a polyline needs at least 2 points, got " +
                           std::to_string(rows));
    Polyline p(rows, columns);
    for (Eigen::Index i = 0; i < rows; ++i)
        for (Eigen::Index j = 0; j < columns; ++j)
            p(i, j) = values[static_cast<std::size_t>(i * columns + j)];
    return p;
}

VertexIndices read_curve_ids(std::istream& in, std::string_view source)
{
    VertexIndices ids;
    for_each_token(
        in,
        [&](std::string_view word, int line)
        {
            int id = -1;
            const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), id);
            if (ec != std::errc() || ptr != word.data() + word.size() || id < 0)
                throw InvalidInput(at(source, line) + quote(word) +
                                   " is not a vertex id (a non-negative integer)");
            ids.push_back(id);
        },
        [](int) {});
    return ids;
}

namespace {

std::ifstream open_text(const std::filesystem::path& file)
{
    std::ifstream in(file);
    if (!in)
        throw IoError(printable(file.string()) + ": cannot open the file");
    return in;
}

}  // namespace

Polyline read_polyline(const std::filesystem::path& file)
{
    std::ifstream in = open_text(file);
    return read_polyline(in, printable(file.string()));
}

VertexIndices read_curve_ids(const std::filesystem::path& file)
{
    std::ifstream in = open_text(file);
    return read_curve_ids(in, printable(file.string()));
}

VertexIndices curve_from_ids(const Mesh& mesh, const VertexIndices& ids, CurveAdjacency adjacency)
{
    if (ids.size() < 2)
        throw InvalidInput("a curve needs at least 2 vertices, got " +
                           std::to_string(ids.size()));
    std::vector<char> seen(mesh.n_vertices(), 0);
    for (std::size_t k = 0; k < ids.size(); ++k)
    {
        const int i = ids[k];
        check_vertex(mesh, i, "curve");
        if (seen[i])
            throw InvalidInput("vertex " + std::to_string(i) + " is repeated");
        seen[i] = 1;
        if (adjacency == CurveAdjacency::Path && k > 0 && !adjacent(mesh, ids[k - 1], i))
            throw InvalidInput("vertices " + std::to_string(ids[k - 1]) + " and " +
                               std::to_string(i) + " (positions " + std::to_string(k - 1) +
                               " and " + std::to_string(k) + ") share no edge");
    }
    return ids;
}

VertexIndices curve_from_waypoints(const Mesh& mesh, const VertexIndices& waypoints)
{
    if (waypoints.size() < 2)
        throw InvalidInput("a curve needs at least 2 waypoints, got " +
                           std::to_string(waypoints.size()));
    for (int w : waypoints)
        check_vertex(mesh, w, "waypoint");
    VertexIndices curve{waypoints.front()};
    std::vector<char> seen(mesh.n_vertices(), 0);
    seen[waypoints.front()] = 1;
    for (std::size_t k = 1; k < waypoints.size(); ++k)
    {
        const int a = waypoints[k - 1];
        const int b = waypoints[k];
        if (a == b)
            throw InvalidInput("waypoint " + std::to_string(a) +
                               " follows itself");
        const detail::PathTree tree =
            detail::shortest_paths(mesh, {a}, kInfinity, b);
        if (tree.parent[b] < 0)
            throw InvalidInput("no path over the mesh joins waypoints " +
                               std::to_string(a) + " and " + std::to_string(b));
        VertexIndices path;
        for (int v = b; v != a; v = tree.parent[v])
            path.push_back(v);
        for (auto it = path.rbegin(); it != path.rend(); ++it)
        {
            if (seen[*it])
                throw InvalidInput("the path from waypoint " +
                                   std::to_string(a) + " to " + std::to_string(b) +
                                   " meets the curve again at vertex " + std::to_string(*it));
            seen[*it] = 1;
            curve.push_back(*it);
        }
    }
    return curve;
}

std::vector<char> visible_vertices(const Mesh& mesh, const Positions& x, const ScreenPlane& view)
{
    const TriangleBvh bvh(x, triangles_of(mesh));
    std::vector<char> visible(x.rows(), 0);
    for (Eigen::Index i = 0; i < x.rows(); ++i)
        visible[i] = sees_camera(bvh, x, static_cast<int>(i), view);
    return visible;
}

VertexIndices curve_from_stroke(const Mesh& mesh, const ScreenPlane& view, const Polyline& stroke,
                                const StrokeOptions& options)
{
    if (stroke.rows() < 2 || stroke.cols() != 2)
        throw InvalidInput(
            "a stroke needs at least 2 screen points (k x 2), got " +
            std::to_string(stroke.rows()) + " x " + std::to_string(stroke.cols()));
    if (!stroke.allFinite())
        throw InvalidInput("a stroke point is not finite");
    if (!(options.radius >= 0.0) || !std::isfinite(options.radius))
        throw InvalidInput("the radius must be finite and non-negative");
    const double edge = mean_edge_length(mesh);
    const bool thin = options.pick == StrokePick::Thin;
    const double radius = options.radius > 0.0 ? options.radius : (thin ? edge : 0.5 * edge);
    const std::vector<double> s = arc_lengths(stroke);

    // Each vertex's nearest stroke point: its screen distance and its arc length along the stroke.
    const Positions x = positions(mesh);
    struct Candidate
    {
        double along;
        double depth;
        int vertex;
    };
    std::vector<Candidate> candidates;
    for (Eigen::Index i = 0; i < x.rows(); ++i)
    {
        const Eigen::Vector2d p = view.project(x.row(i).transpose());
        double best = kInfinity;
        double along = 0.0;
        for (Eigen::Index j = 0; j + 1 < stroke.rows(); ++j)
        {
            const Eigen::Vector2d a = stroke.row(j).transpose();
            const Eigen::Vector2d d = stroke.row(j + 1).transpose() - a;
            const double dd = d.squaredNorm();
            const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
            const double distance = (a + t * d - p).norm();
            if (distance < best)
            {
                best = distance;
                along = s[j] + t * (s[j + 1] - s[j]);
            }
        }
        if (best <= radius)
            candidates.push_back(
                {along, view.towards.dot(x.row(i).transpose()), static_cast<int>(i)});
    }
    if (!candidates.empty())
    {
        const TriangleBvh bvh(x, triangles_of(mesh));
        candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                        [&](const Candidate& c)
                                        { return !sees_camera(bvh, x, c.vertex, view); }),
                         candidates.end());
    }
    if (candidates.size() < 2)
        throw InvalidInput("the stroke picks " +
                           std::to_string(candidates.size()) + " visible vertices within " +
                           std::to_string(radius) + " of it (a curve needs 2)");
    VertexIndices curve;
    if (!thin)
    {
        std::sort(candidates.begin(), candidates.end(),
                  [](const Candidate& a, const Candidate& b) {
                      return std::tie(a.along, b.depth, a.vertex) <
                             std::tie(b.along, a.depth, b.vertex);
                  });
        for (const Candidate& c : candidates)
            curve.push_back(c.vertex);
        return curve;
    }
    // The tree's lowest-index rule breaks ties, so the candidates are numbered nearest the
    // camera first, then by vertex.
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b)
              { return std::tie(b.depth, a.vertex) < std::tie(a.depth, b.vertex); });
    Positions screen(static_cast<Eigen::Index>(candidates.size()), 3);
    for (std::size_t k = 0; k < candidates.size(); ++k)
    {
        const Eigen::Vector2d q = view.project(x.row(candidates[k].vertex).transpose());
        screen.row(static_cast<Eigen::Index>(k)) << q.x(), q.y(), 0.0;
    }
    const PointTree tree(screen);
    // A quarter edge a step, or fewer steps on a stroke far longer than the mesh's edges.
    const double length = s.back();
    const double step = std::max(0.25 * edge, length / kMaxStrokeSamples);
    const std::size_t steps = step > 0.0 ? static_cast<std::size_t>(std::ceil(length / step)) : 0;
    std::vector<double> along(steps + 1);
    for (std::size_t k = 0; k <= steps; ++k)
        along[k] = std::min(length, static_cast<double>(k) * step);
    const Polyline samples = resample_by_arc_length(stroke, along);
    std::vector<char> taken(candidates.size(), 0);
    int hint = -1;
    for (Eigen::Index k = 0; k < samples.rows(); ++k)
    {
        const Vec3 p(samples(k, 0), samples(k, 1), 0.0);
        hint = tree.nearest(p, hint);
        if (taken[hint] || (screen.row(hint).transpose() - p).norm() > radius)
            continue;
        taken[hint] = 1;
        curve.push_back(candidates[hint].vertex);
    }
    if (curve.size() < 2)
        throw InvalidInput("the stroke's samples find " +
                           std::to_string(curve.size()) + " visible vertices within " +
                           std::to_string(radius) + " of them (a curve needs 2)");
    return curve;
}

CurveField curve_field(const Mesh& mesh, const std::vector<VertexIndices>& curves,
                       const VertexIndices& fixed, const StrengthOptions& strength)
{
    CurveField field = detail::curve_labels(mesh, curves, fixed);
    VertexIndices all;
    for (const VertexIndices& curve : curves)
        all.insert(all.end(), curve.begin(), curve.end());
    field.strength = strength_field(mesh, all, strength, fixed);
    return field;
}

CurveField detail::curve_labels(const Mesh& mesh, const std::vector<VertexIndices>& curves,
                                const VertexIndices& fixed)
{
    if (curves.empty())
        throw InvalidInput("no curve");
    const std::size_t n = mesh.n_vertices();
    // Every curve vertex's curve and position: the labels the shortest paths carry outwards.
    std::vector<int> curve_of(n, -1), position_of(n, -1);
    VertexIndices all;
    for (std::size_t c = 0; c < curves.size(); ++c)
    {
        if (curves[c].empty())
            throw InvalidInput("curve " + std::to_string(c) + " is empty");
        for (std::size_t k = 0; k < curves[c].size(); ++k)
        {
            const int i = curves[c][k];
            check_vertex(mesh, i, "curve");
            if (curve_of[i] >= 0)
                throw InvalidInput("vertex " + std::to_string(i) + " is on curve " +
                                   std::to_string(curve_of[i]) + " and again on curve " +
                                   std::to_string(c));
            curve_of[i] = static_cast<int>(c);
            position_of[i] = static_cast<int>(k);
            all.push_back(i);
        }
    }
    CurveField field;
    field.fixed.assign(n, 0);
    for (int i : fixed)
    {
        check_vertex(mesh, i, "fixed");
        if (curve_of[i] >= 0)
            throw InvalidInput("fixed vertex " + std::to_string(i) + " is on curve " +
                               std::to_string(curve_of[i]));
        field.fixed[i] = 1;
    }
    const detail::PathTree tree = detail::shortest_paths(mesh, all);
    field.curve.assign(n, -1);
    field.position.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i)
        if (tree.source[i] >= 0)
        {
            field.curve[i] = curve_of[tree.source[i]];
            field.position[i] = position_of[tree.source[i]];
        }
    return field;
}

}  // namespace lapdeform
