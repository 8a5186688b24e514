#pragma once
/// \file strength_field.h
/// How strongly each vertex follows the handle: a distance from the handle, normalised by its
/// largest value, mapped through a falloff (docs/method.md#strength-field; the report's two
/// decays: docs/method.md#report-system).

#include <lapdeform/types.h>

#include <limits>
#include <vector>

namespace lapdeform {

/// How the strength field propagates from the handle.
enum class DistanceKind
{
    Hops,      ///< unweighted shortest path: number of mesh edges (the report)
    Geodesic,  ///< shortest path over edge lengths (Dijkstra), an approximation of geodesic distance
    Harmonic,  ///< 1 − h, h the harmonic function that is 1 on the handle and 0 on the fixed set
               ///< (or the far region): smooth and independent of the triangulation (Zayer et
               ///< al., "Harmonic Guidance for Surface Deformation", Eurographics 2005)
};

/// The shape of the falloff from the handle (t = 0) to the farthest vertex (t = 1).
enum class FalloffKind
{
    Linear,      ///< f(t) = 1 − t (the report's first decay)
    Sigmoid,     ///< f(t) = 1 − σ(a·t − b), σ(x) = 1/(1 + e^−x): the report's second decay
                 ///< (its `transRatio = sigmoid(56 d/d_max − 12)` is the identity's share)
    Smoothstep,  ///< f(t) = 1 − (3t² − 2t³): C¹, flat at both ends
    None,        ///< f(t) = 1: every vertex takes the full handle transform
};

/// A falloff with its constants.
struct Falloff
{
    FalloffKind kind = FalloffKind::Smoothstep;  ///< default: smoothstep
    double sigmoid_slope = 56.0;   ///< a of the sigmoid; 56 is the report's value
    double sigmoid_offset = 12.0;  ///< b of the sigmoid; 12 is the report's value
};

/// The strength at normalised distance `t`. Linear, smoothstep and none give exactly 1 at t = 0
/// and (but for none) 0 at t = 1; the report's sigmoid gives 1 − σ(−12) ≈ 0.999994 at t = 0,
/// ½ at t = b/a ≈ 0.214 and ≈ 8e−20 at t = 1. All are non-increasing in t.
/// \pre 0 ≤ t ≤ 1 (values outside are clamped)
double falloff(const Falloff& falloff, double t);

/// Hop counts from the nearest seed by breadth-first search over mesh edges.
/// \return #V distances; +∞ for vertices farther than `max_hops` or not reachable.
/// \throw InvalidInput when a seed is out of range.
std::vector<double> bfs_hops(const Mesh& mesh, const VertexIndices& seeds,
                             double max_hops = std::numeric_limits<double>::infinity());

/// Shortest-path distances over edge lengths from the nearest seed (Dijkstra).
/// Never shorter than the Euclidean distance; exact along straight chains of collinear edges.
/// \return #V distances; +∞ for vertices farther than `max_distance` or not reachable.
/// \throw InvalidInput when a seed is out of range.
std::vector<double> dijkstra_distances(const Mesh& mesh, const VertexIndices& seeds,
                                       double max_distance = std::numeric_limits<double>::infinity());

/// Solves for the harmonic function h on `mesh`: Δh = 0 (clamped cotangent Laplacian, so
/// 0 ≤ h ≤ 1 by the discrete maximum principle) with h = 1 on `ones` and h = 0 on `zeros`.
/// \return #V values; 0 at vertices not connected to `ones`.
/// \throw InvalidInput when `ones` is empty, the sets overlap or an index is out of range;
///        SolverError when the system cannot be factored.
std::vector<double> harmonic_field(const Mesh& mesh, const VertexIndices& ones,
                                   const VertexIndices& zeros);

/// Options of `strength_field`.
struct StrengthOptions
{
    DistanceKind distance = DistanceKind::Geodesic;  ///< default: geodesic (the paper)
    Falloff falloff;                                 ///< default: smoothstep
    double far_region = 0.9;  ///< Harmonic without a fixed set: h = 0 where the geodesic distance
                              ///< is at least this fraction of its maximum; default 0.9
};

/// A per-vertex strength s_i ∈ [0, 1] and the distances it came from.
struct StrengthField
{
    std::vector<double> distance;  ///< #V distance d_i from the handle (+∞ where unreachable)
    std::vector<double> strength;  ///< #V s_i = falloff(d_i / d_max); 0 where unreachable
    double max_distance = 0.0;     ///< d_max over the reachable vertices
    int unreachable = 0;           ///< vertices the handle cannot reach (other components)
};

/// The strength field of a handle: s_i = falloff(t_i) with t_i = d_i / d_max, d_max the largest
/// finite distance from the handle (the report's normalisation). With a fixed set, t_i =
/// d_i / (d_i + e_i), e_i the distance to the fixed set, so t is 0 on the handle and 1 on the fixed
/// set; the harmonic field uses the fixed set as its zero boundary instead. When every reachable
/// vertex is at distance 0 (e.g. the handle is everything), t = 0 throughout.
/// \throw InvalidInput when `handle` is empty or has an index out of range, the sigmoid's slope is
///        not positive, or as `harmonic_field` does.
StrengthField strength_field(const Mesh& mesh, const VertexIndices& handle,
                             const StrengthOptions& options = {}, const VertexIndices& fixed = {});

}  // namespace lapdeform
