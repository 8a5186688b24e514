#pragma once
/// \file metrics.h
/// Measures of a deformation, for comparing weighting schemes fairly
/// (docs/method.md#comparing-schemes): how well the constraints are met and how much of the
/// surface's detail and local shape survives.
///
/// Every metric depends on the rest mesh, the deformed positions and the constraints alone,
/// never on the scheme that produced the deformation. Where a metric needs edge weights it uses
/// one fixed reference, the clamped cotangent weights of the rest mesh
///
///     w_ij = max(0, ½ (cot α_ij + cot β_ij))      (Pinkall & Polthier 1993),
///
/// which are symmetric and non-negative (a negative weight would reward the ARAP energy for
/// distorting an edge). As in `laplacian_matrix` with `DegenerateTriangles::Skip`, degenerate
/// rest triangles give no weight to their edges.
///
/// The per-vertex rotations R_i are those of the ARAP energy (see `arap_rotations`). They let
/// the detail residual and the flip count accept details that turn with the surface, as a
/// handle rotation intends, while still seeing details that change shape or size.

#include <lapdeform/types.h>

#include <array>
#include <optional>
#include <vector>

namespace lapdeform {

/// Options of the metrics.
struct MetricsOptions
{
    double degenerate_tolerance = 1e-10;  ///< a rest triangle with 2·area ≤ tolerance ·
                                          ///< (longest edge)² is degenerate and skipped (see
                                          ///< `is_degenerate_triangle`); default 1e-10, as
                                          ///< `LaplacianOptions`
};

/// What `measure_deformation` reports. Means and maxima over an empty set are 0.
struct DeformationMetrics
{
    double handle_error_max = 0.0;  ///< max_{i∈H} ‖x_i − q_i‖ / d, d the diagonal of the rest
                                    ///< mesh's bounding box
    double handle_error_rms = 0.0;  ///< sqrt(mean_{i∈H} ‖x_i − q_i‖²) / d
    double detail_residual = 0.0;   ///< sqrt(Σ_i ‖δ'_i − R_i δ_i‖² / Σ_i ‖δ_i‖²) with the
                                    ///< reference operator (see `measure_deformation`); 0 for a
                                    ///< rigid motion, |k − 1| for a uniform scale by k
    std::optional<double> volume_ratio;  ///< V'/V of the signed volumes; nullopt when the rest
                                         ///< mesh is not closed or V = 0
    double edge_distortion_mean = 0.0;  ///< mean over edges of |ℓ'/ℓ − 1|, rest edges of
                                        ///< length 0 skipped
    double edge_distortion_max = 0.0;   ///< max over the same edges of |ℓ'/ℓ − 1|
    double area_distortion_mean = 0.0;  ///< mean over triangles of |log(A'/A)|, degenerate rest
                                        ///< triangles and collapsed ones (A' = 0) skipped
    double area_distortion_max = 0.0;   ///< max over the same triangles of |log(A'/A)|
    double angle_distortion_mean_degrees = 0.0;  ///< mean over the corners of non-degenerate
                                                 ///< rest triangles of |θ' − θ|, in degrees
    double arap_energy = 0.0;  ///< the normalised ARAP energy (see `arap_energy`); 0 for a rigid
                               ///< motion, (k − 1)² for a uniform scale by k
    double negative_cotangent_share = 0.0;  ///< of the rest mesh (see `negative_cotangent_share`)
    int flipped_triangles = 0;    ///< non-degenerate rest triangles turned over (see
                                  ///< `measure_deformation`)
    int collapsed_triangles = 0;  ///< non-degenerate rest triangles of area exactly 0 after the
                                  ///< deformation: left out of the area distortion and the flips
};

/// One measure of `DeformationMetrics` under the name every front end gives it: the key of the
/// driver's JSON records and of the Python module's dicts, and the column of comparison tables.
struct MetricColumn
{
    const char* name;     ///< "handle_rms", …; unique among `metric_columns()`
    const char* meaning;  ///< its unit or normalisation, in a few words
    double (*value)(const DeformationMetrics&);  ///< the measure; NaN where it does not apply
                                                 ///< (the volume ratio of an open mesh)
    bool count = false;     ///< an integer count of triangles (`value` is exact); default false
    bool tabulated = true;  ///< a column of comparison tables (false: in records only); default
                            ///< true
};

/// Every field of `DeformationMetrics` once: first the columns of comparison tables, in the
/// order they show them (handle_rms, handle_max, detail, volume, edge_mean, edge_max,
/// area_mean, area_max, angle_deg, arap, flipped), then collapsed and negative_cotangent_share.
const std::vector<MetricColumn>& metric_columns();

/// The angles of triangle (p0, p1, p2) at its corners, each as atan2(‖u × v‖, u·v) of the two
/// sides u, v leaving the corner (accurate for angles near 0 and π, unlike acos).
/// \return {∠p0, ∠p1, ∠p2} in radians, in [0, π]; an angle at a zero-length side is 0.
std::array<double, 3> corner_angles(const Vec3& p0, const Vec3& p1, const Vec3& p2);

/// \return true when `mesh` has a face and no boundary halfedge (isolated vertices do not count).
bool is_closed(const Mesh& mesh);

/// The signed volume Σ_f p0 · (p1 × p2) / 6 over the faces (p0, p1, p2) of `mesh` at positions
/// `x`: the enclosed volume for a closed, outward-oriented mesh, its negative for an inward one
/// (for an open mesh, the volume of the cone from the origin). The products are formed about a
/// point of the surface, so a mesh far from the origin loses no digits to it.
/// \param x #V × 3 positions
/// \throw InvalidInput when `x` does not have one row per vertex.
double signed_volume(const Mesh& mesh, const Positions& x);

/// The signed volume of `mesh` at its own points.
double signed_volume(const Mesh& mesh);

/// The volume each face sweeps as the mesh moves on straight lines from `before` to `after`
/// (x(t) = before + t·d, d = after − before): the flux through the moving face of the velocity
/// v = d, interpolated linearly over the face,
///
///     V_f = ∫₀¹ ∫_{f(t)} v · n dA dt = (N + ½ (e₁ × g₂ + g₁ × e₂) + ⅓ g₁ × g₂) · (d₀ + d₁ + d₂) / 6,
///
/// for the face (p₀, p₁, p₂) at `before` with e_k = p_k − p₀, N = e₁ × e₂, g_k = d_k − d₀.
/// Positive where the face moves outwards (along its normal); it does not depend on the origin.
/// Summed over a closed mesh the sweeps are the change of `signed_volume`, exactly; summed over a
/// part they are what that part's surface swept, which a rigid motion of the part alone makes
/// non-zero wherever its boundary is open, and which follows the chords, not the arcs, of a
/// rotation. A translation by t sweeps A_f n_f · t, a scaling by k about the origin
/// (k³ − 1) p₀ · (p₁ × p₂) / 6.
/// \param before, after #V × 3 positions
/// \return one volume per face, by face index
/// \throw InvalidInput when `before` or `after` does not have one row per vertex.
Eigen::VectorXd swept_volumes(const Mesh& mesh, const Positions& before, const Positions& after);

/// The share of the edges of `mesh` whose cotangent weight ½ (cot α + cot β) (unclamped) is
/// negative, out of the edges with at least one non-degenerate triangle.
/// \return a value in [0, 1]; 0 when no edge has a non-degenerate triangle.
double negative_cotangent_share(const Mesh& mesh, const MetricsOptions& options = {});

/// The ARAP rotation of every vertex (Sorkine & Alexa 2007, §3): with the reference weights
/// w_ij, e_ij = p_i − p_j at rest and e'_ij = x_i − x_j deformed, R_i is the rotation closest to
/// the one-ring's motion, V Uᵀ from the SVD U Σ Vᵀ = Σ_j w_ij e_ij e'_ijᵀ, with the column of U of
/// the smallest singular value negated when that makes det R_i = −1 (so R_i is never a
/// reflection). R_i is exact for a rigid motion; it is I for a vertex without a positive weight.
/// \param rest     the rest mesh (its points are P)
/// \param deformed #V × 3 positions x
/// \return #V rotations
/// \throw InvalidInput when `deformed` does not have one row per vertex.
std::vector<Mat3> arap_rotations(const Mesh& rest, const Positions& deformed,
                                 const MetricsOptions& options = {});

/// The ARAP energy (Sorkine & Alexa 2007), normalised by that of collapsing every edge:
///
///     E = Σ_i Σ_{j∈N(i)} w_ij ‖e'_ij − R_i e_ij‖²  /  Σ_i Σ_{j∈N(i)} w_ij ‖e_ij‖²,
///
/// w_ij the reference (clamped cotangent) weights, R_i the `arap_rotations`. Dimensionless and
/// unchanged by a rigid motion of either mesh; 0 for a rigid motion, (k − 1)² for a uniform scale
/// by k. 0 when no weight is positive.
/// \param deformed #V × 3 positions
/// \throw InvalidInput when `deformed` does not have one row per vertex.
double arap_energy(const Mesh& rest, const Positions& deformed, const MetricsOptions& options = {});

/// Every metric of a deformation of `rest` to `deformed` with handle targets `handle_targets`.
///
/// **Detail residual.** δ = L P and δ' = L x with the reference operator row-normalised,
/// δ_i = p_i − Σ_j w_ij p_j / Σ_j w_ij (the offset of a vertex from the weighted centroid of its
/// neighbours; the row normalisation makes each vertex count by the size of its detail, not by
/// the sum of its weights), and the residual is sqrt(Σ_i ‖δ'_i − R_i δ_i‖² / Σ_i ‖δ_i‖²) over the
/// vertices with a positive weight, R_i the `arap_rotations`. A detail turned with its one-ring
/// costs nothing; one that changes shape or size does. (Comparing δ' with δ unrotated would
/// charge every scheme for the rotation the handle asks for.) 0 when every δ_i is 0, which
/// happens only when no weight is positive.
///
/// **Flipped triangles.** A non-degenerate rest triangle with normal n = (p1 − p0) × (p2 − p0)
/// is flipped when its deformed normal n' satisfies n' · (R_0 + R_1 + R_2) n < 0, R_k the ARAP
/// rotations of its corners: it faces away from where its neighbourhood turned it. Comparing n'
/// with n itself would count every triangle that a rotation by more than 90° carries; this way a
/// rigid motion flips nothing. A mirror image of a flat or symmetric one-ring is a rigid motion
/// of it, so a reflection of the whole mesh flips only some triangles (none of an icosphere's):
/// it shows in the sign of `volume_ratio`.
///
/// To measure every constraint, pass the fixed vertices with the handle (and their rest
/// positions with the targets).
/// \param rest           the rest mesh (#V vertices, its points P)
/// \param deformed       #V × 3 deformed positions x
/// \param handle         the constrained vertices H
/// \param handle_targets |H| × 3 targets q, row k for `handle[k]`
/// \throw InvalidInput naming `measure_deformation` when `deformed` does not have one row per
///        vertex, `handle_targets` not one row per handle vertex, a handle index is out of range
///        or the rest mesh's bounding box has a zero diagonal (no vertex, or all at one point).
DeformationMetrics measure_deformation(const Mesh& rest, const Positions& deformed,
                                       const VertexIndices& handle, const Positions& handle_targets,
                                       const MetricsOptions& options = {});

}  // namespace lapdeform
