#pragma once
/// \file predicates.h
/// Exact geometric predicates: the orientation of three points in the plane and of four points
/// in space, and the intersection tests of closed segments and triangles built on them.
///
/// Orientations are determinants with Shewchuk's static error bound ("Adaptive Precision
/// Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997), re-evaluated in exact
/// expansion arithmetic when the coordinate differences are exact in double and otherwise in
/// quadruple precision. Only a configuration degenerate to within that precision (in practice:
/// exactly coplanar, collinear or touching) counts as degenerate. Touching counts as
/// intersecting.

#include <lapdeform/types.h>

#include <Eigen/Core>

#include <array>

namespace lapdeform {

/// Three vertex indices of a triangle.
using Triangle = std::array<int, 3>;

/// The sign of det[a − c; b − c]: +1 when a, b, c turn counter-clockwise, −1 clockwise, 0 when
/// they are collinear (or coincide). Swapping two arguments negates it exactly.
int orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c);

/// The sign of (b − a) × (c − a) · (d − a): +1 when d lies on the side of the plane (a, b, c)
/// that its normal (b − a) × (c − a) points to, −1 on the other side, 0 when the four points
/// are coplanar (a degenerate triangle a, b, c included). Swapping two arguments negates it
/// exactly.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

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

}  // namespace lapdeform
