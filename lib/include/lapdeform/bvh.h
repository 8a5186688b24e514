#pragma once
/// \file bvh.h
/// Spatial queries on triangle and point sets: exact-predicate triangle–triangle and
/// segment–triangle tests, a bounding-volume hierarchy over triangles (box overlap, ray casts,
/// nearest points, segment tests, signed crossings of axis-parallel lines), a k-d tree over
/// points, and generalised winding numbers.
///
/// Why lapdeform has its own: of the spatial indices Debian 12 packages, nanoflann indexes points
/// only, Embree casts single-precision rays and has no triangle–triangle test, and FCL brings
/// libccd and octomap for a collision test this module does in a hundred lines. The volumetric
/// graph needs exact shared-vertex rules for the triangles of one mesh (adjacent triangles touch
/// but must not count as intersecting), double precision and refitting after every offset step.
///
/// Predicates are orientation determinants with Shewchuk's static error bound, re-evaluated in
/// quadruple precision where double precision cannot sign them; only a configuration degenerate
/// to within that precision (in practice: exactly coplanar, collinear or touching) counts as
/// degenerate. Touching counts as intersecting.

#include <lapdeform/types.h>

#include <Eigen/Geometry>

#include <array>
#include <limits>
#include <optional>
#include <vector>

namespace lapdeform {

/// Three vertex indices of a triangle.
using Triangle = std::array<int, 3>;

/// An axis-aligned box.
using Box3 = Eigen::AlignedBox3d;

/// \return true when the closed segment [p, q] and the closed triangle (a, b, c) have a point in
///         common (coplanar configurations included). A degenerate triangle is tested as the
///         segments of its sides.
bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                 const Vec3& c);

/// \return true when the closed triangles (a0, a1, a2) and (b0, b1, b2) have a point in common
///         (touching counts; coplanar overlaps included). Each triangle is tested as its three
///         sides against the other, which decides both the general and the coplanar case.
bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                         const Vec3& b1, const Vec3& b2);

/// Whether two triangles of one vertex set intersect in more than the vertices and edges they
/// share by index:
/// - no shared index: `triangles_intersect`;
/// - one shared vertex v: whether the side opposite v of either triangle meets the other (two
///   convex sets that share v meet elsewhere only then);
/// - a shared edge: only when both triangles lie in one plane on the same side of the edge (a
///   fold); otherwise two triangles meet only along the line of their planes, which is the edge;
/// - the same three indices: false (a duplicate face is not an intersection).
/// \param t, u vertex indices of the two triangles (any ids: indices are only compared)
/// \param tp, up their corner positions, in the order of `t` and `u`
bool triangles_intersect_apart_from_shared(const Triangle& t, const std::array<Vec3, 3>& tp,
                                           const Triangle& u, const std::array<Vec3, 3>& up);

/// Solid angle of triangle (a, b, c) seen from p, signed (positive when the triangle winds
/// counter-clockwise seen from p), by van Oosterom & Strackee's formula
/// Ω = 2 atan2(a·(b × c), |a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|), corners relative to p.
/// \return a value in (−2π, 2π); 0 when p is a corner or on the triangle's plane outside it.
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);

/// Generalised winding number (Jacobson, Kavan & Sorkine-Hornung, "Robust inside-outside
/// segmentation using generalized winding numbers", SIGGRAPH 2013): Σ Ω_f(p) / 4π over the
/// triangles. 1 inside and 0 outside a closed outward-oriented surface (−1 inside an inward
/// one), ½ on it, and a smooth measure of insideness for open or broken surfaces. O(F).
/// \param vertices #V × 3
/// \param triangles indices into the rows of `vertices`
double winding_number(const Positions& vertices, const std::vector<Triangle>& triangles,
                      const Vec3& p);

/// Generalised winding number of `mesh` at p (see above).
double winding_number(const Mesh& mesh, const Vec3& p);

/// \return the triangles of `mesh` as vertex indices, in face order.
std::vector<Triangle> triangles_of(const Mesh& mesh);

/// Where a ray met a triangle.
struct RayHit
{
    double t = 0.0;    ///< distance along the ray, in units of the direction's length
    int triangle = -1; ///< index into the hierarchy's triangles
};

/// The closest point of a triangle set to a query point.
struct NearestPoint
{
    int triangle = -1;  ///< −1 when no triangle is within the search radius
    Vec3 point = Vec3::Zero();
    double distance = std::numeric_limits<double>::infinity();
};

/// A triangle crossed by an axis-parallel line.
struct LineCrossing
{
    double x = 0.0;  ///< where along the line (its x coordinate)
    int sign = 0;    ///< +1 when the triangle's normal points along +x, −1 against it
};

/// A bounding-volume hierarchy over the triangles of a vertex set: a binary tree of axis-aligned
/// boxes split at the median of the longest axis of the triangles' centroids, with at most four
/// triangles per leaf. Building is O(F log F); `refit` recomputes the boxes for moved vertices in
/// O(F) (the tree stays valid, only less tight, as vertices move a little).
class TriangleBvh
{
  public:
    TriangleBvh() = default;

    /// \param vertices #V × 3
    /// \param triangles indices into `vertices` (degenerate triangles are allowed)
    TriangleBvh(Positions vertices, std::vector<Triangle> triangles);

    /// Replaces the vertex positions (same count) and recomputes every box.
    void refit(const Positions& vertices);

    const std::vector<Triangle>& triangles() const { return triangles_; }

    /// \return the corners of triangle `t`.
    std::array<Vec3, 3> corners(int t) const
    {
        const Triangle& f = triangles_[t];
        return {points_[f[0]], points_[f[1]], points_[f[2]]};
    }

    /// Fills `out` with the triangles whose bounding boxes overlap `box` (cleared first).
    void overlapping(const Box3& box, std::vector<int>& out) const;

    /// Fills `out` with the pairs {a, b} of a triangle a of this hierarchy and a triangle b of
    /// `other` whose boxes overlap, for the a flagged in `wanted` (#F of this; empty: all), by
    /// traversing both trees at once (cleared first). With `other` the same object it lists each
    /// unordered pair of distinct triangles once, as a < b, when a or b is wanted.
    void overlapping_pairs(const TriangleBvh& other, const std::vector<char>& wanted,
                           std::vector<std::array<int, 2>>& out) const;

    /// The first triangle hit by the ray origin + t·direction, 0 ≤ t ≤ max_t (Möller & Trumbore
    /// 1997, hits on edges included), skipping triangles that have `ignore_vertex` as a corner
    /// (a ray cast from a vertex of the set).
    std::optional<RayHit> cast_ray(const Vec3& origin, const Vec3& direction,
                                   double max_t = std::numeric_limits<double>::infinity(),
                                   int ignore_vertex = -1) const;

    /// The closest point of the triangles to p, searched within `max_distance` (the result has
    /// triangle −1 when nothing is that close).
    NearestPoint nearest(const Vec3& p,
                         double max_distance = std::numeric_limits<double>::infinity()) const;

    /// \return true when the closed segment [p, q] meets a triangle that does not have
    ///         `ignore_vertex` as a corner.
    bool intersects_segment(const Vec3& p, const Vec3& q, int ignore_vertex = -1) const;

    /// The triangles crossed by the line {(x, y, z) : x ∈ ℝ}, sorted by x. A line through an
    /// edge or vertex is counted once by a top-left rule on the triangles' projections onto the
    /// yz plane (as rasterisers do), independent of the triangles' orientation, so for a closed
    /// surface Σ_{crossings with x_c > x} sign is exactly its winding number at (x, y, z) away
    /// from the crossings. Triangles parallel to the line are not crossings.
    std::vector<LineCrossing> x_line_crossings(double y, double z) const;

  private:
    struct Node
    {
        Box3 box;
        int first = 0;   ///< leaf: first index into order_; inner: index of the right child
        int count = 0;   ///< leaf: number of triangles; inner: 0 (the left child follows)
    };

    int build(int first, int count, std::vector<Vec3>& centroids);
    void update_boxes();
    Box3 refit_node(int node);

    std::vector<Vec3> points_;  ///< the vertices (rows of a Positions are strided)
    std::vector<Triangle> triangles_;
    std::vector<Box3> boxes_;   ///< per triangle
    std::vector<int> order_;  ///< triangle indices, leaves' ranges contiguous
    std::vector<Node> nodes_; ///< depth-first; node 0 is the root
};

/// A k-d tree over points: nearest-neighbour and fixed-radius queries. Building is O(N log N).
class PointTree
{
  public:
    PointTree() = default;

    /// \param points N × 3
    explicit PointTree(Positions points);

    /// \return the index of the point nearest to p (the lowest index on ties), −1 when empty.
    /// \param hint a point index (or −1) whose distance bounds the search from the start: a
    ///        good guess, such as the answer for a nearby query, makes the search faster
    int nearest(const Vec3& p, int hint = -1) const;

    /// Fills `out` with the indices of the points within `radius` of p (closed ball), in no
    /// particular order (cleared first).
    void within(const Vec3& p, double radius, std::vector<int>& out) const;

    const Positions& points() const { return points_; }

  private:
    void build(int first, int count);
    void nearest(int first, int count, const Vec3& p, int& best, double& best_d2) const;
    void within(int first, int count, const Vec3& p, double r2, std::vector<int>& out) const;

    Positions points_;
    std::vector<int> order_;  ///< the points, in k-d order: a range's median splits it
    std::vector<int> axis_;   ///< the split axis of the range whose median is at this position
};

}  // namespace lapdeform
