#pragma once
/// \file bvh.h
/// Spatial queries on triangle and point sets: a bounding-volume hierarchy over triangles (box
/// overlap, ray casts, nearest points, segment tests, signed crossings of axis-parallel lines),
/// a k-d tree over points, and generalised winding numbers. The hierarchy's segment tests and
/// line crossings are decided by the exact predicates of predicates.h.
///
/// Why the hierarchy is lapdeform's own: of the spatial indices Debian 12 packages, nanoflann
/// indexes points only (it is the k-d tree behind `PointTree`), Embree casts single-precision
/// rays and has no triangle–triangle test, and FCL brings libccd and octomap for a collision
/// test predicates.h does in a hundred lines. The volumetric graph needs exact shared-vertex
/// rules for the triangles of one mesh (adjacent triangles touch but must not count as
/// intersecting), double precision and refitting after every offset step.

#include <lapdeform/predicates.h>
#include <lapdeform/types.h>

#include <Eigen/Geometry>

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace lapdeform {

/// An axis-aligned box.
using Box3 = Eigen::AlignedBox3d;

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
/// Distances are squared Euclidean ones evaluated in double as Δx² + Δy² + Δz², so that equal
/// distances (ties) are decided the same way on every platform.
class PointTree
{
  public:
    /// An empty tree.
    PointTree();

    /// \param points N × 3
    explicit PointTree(Positions points);

    ~PointTree();
    PointTree(PointTree&&) noexcept;
    PointTree& operator=(PointTree&&) noexcept;

    /// \return the index of the point nearest to p (the lowest index among the points at the
    ///         least distance), −1 when empty. The answer does not depend on `hint`.
    /// \param hint a point index (or −1) whose distance bounds the search from the start: a
    ///        good guess, such as the answer for a nearby query, makes the search faster
    /// \pre −1 ≤ hint < N
    int nearest(const Vec3& p, int hint = -1) const;

    /// Fills `out` with the indices of the points within `radius` of p (closed ball: distance
    /// ≤ radius), in increasing order (cleared first).
    void within(const Vec3& p, double radius, std::vector<int>& out) const;

    /// \return the points, N × 3.
    const Positions& points() const;

  private:
    struct Index;
    std::unique_ptr<Index> index_;
};

}  // namespace lapdeform
