#pragma once
/// \file laplacian.h
/// Discrete Laplace operators on triangle meshes: pure per-triangle weight kernels and a sparse
/// assembler built on them (docs/method.md#laplacian).
///
/// **Sign convention.** lapdeform's L is positive semi-definite, as in the report and in
/// Sorkine et al. 2004: (L x)_i = Σ_j w_ij (x_i − x_j), so the diagonal is positive, the
/// off-diagonal entries are −w_ij, every row sums to zero and δ = L·P are the Laplacian (differential)
/// coordinates. (libigl's `cotmatrix` is the negative of this.)
///
/// **Normalisation.** `Normalization::Row` divides each row by its diagonal Σ_j w_ij, giving
/// 1 on the diagonal and −w_ij / Σ_k w_ik off it; for uniform weights this is exactly the report's
/// operator. `Normalization::None` keeps the raw weights; the cotangent operator is then symmetric.

#include <lapdeform/types.h>

#include <Eigen/SparseCore>

#include <array>

namespace lapdeform {

/// The edge weights of the Laplacian.
enum class Weighting
{
    Uniform,    ///< w_ij = 1 (the report)
    Cotangent,  ///< w_ij = ½ (cot α_ij + cot β_ij) (Pinkall & Polthier 1993; the paper)
    MeanValue,  ///< w_ij = (tan(γ_ij/2) + tan(γ'_ij/2)) / ‖p_j − p_i‖ (Floater 2003); not symmetric
    IntrinsicDelaunay,  ///< cotangent weights of the intrinsic Delaunay triangulation (Bobenko &
                        ///< Springborn, "A discrete Laplace–Beltrami operator for simplicial
                        ///< surfaces", 2007): edges are flipped, on their lengths alone, until
                        ///< every edge's opposite angles sum to at most π, so every weight is
                        ///< non-negative and slivers and collinear triangles are flipped away. The
                        ///< operator couples the vertices of the flipped triangulation (a flip
                        ///< that would duplicate an edge is skipped, and its weight clamped).
};

/// How each row of the operator is scaled.
enum class Normalization
{
    None,  ///< raw weights: diagonal Σ_j w_ij
    Row,   ///< rows divided by Σ_j w_ij: diagonal 1, the report's convention
};

/// What the assembler does with a degenerate triangle (see `is_degenerate_triangle`).
enum class DegenerateTriangles
{
    Skip,   ///< the triangle contributes no cotangent or mean-value weight (its edges keep the
            ///< weights of their other triangle); uniform weights do not look at geometry
    Error,  ///< throw InvalidInput naming the first such triangle
};

/// Options of `laplacian_matrix`.
struct LaplacianOptions
{
    Weighting weighting = Weighting::Cotangent;             ///< default: cotangent, the paper's choice
    Normalization normalization = Normalization::Row;       ///< default: Row (diagonal 1), so the
                                                            ///< constraint weight means the same for every scheme
    bool clamp_negative = false;                            ///< set negative cotangent edge weights to 0
                                                            ///< (the diagonal follows); default off: the
                                                            ///< unclamped operator keeps linear precision
    DegenerateTriangles degenerate = DegenerateTriangles::Skip;  ///< default: Skip
    double degenerate_tolerance = 1e-10;  ///< a triangle is degenerate when 2·area ≤ tolerance ·
                                          ///< (longest edge)², i.e. its smallest angle is below
                                          ///< about `tolerance` radians; default 1e-10
};

/// \return true when 2·area(p0, p1, p2) ≤ `tolerance` · (longest edge)², including zero-length edges.
bool is_degenerate_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, double tolerance = 1e-10);

/// The cotangents of the three corner angles of triangle (p0, p1, p2), computed as u·v / ‖u × v‖
/// (never through acos or tan). Scale-invariant.
/// \return {cot ∠p0, cot ∠p1, cot ∠p2}; entries are ±∞ or NaN for a degenerate triangle.
std::array<double, 3> corner_cotangents(const Vec3& p0, const Vec3& p1, const Vec3& p2);

/// tan(θ/2) of the angle θ at `center` between `a` and `b`, as ‖u × v‖ / (‖u‖‖v‖ + u·v).
/// \return +∞ when θ = π, NaN when a side has zero length.
double half_angle_tangent(const Vec3& center, const Vec3& a, const Vec3& b);

/// One triangle's share of the mean-value weight of halfedge i → j: tan(γ/2) / ‖p_j − p_i‖,
/// γ the angle at p_i of triangle (p_i, p_j, p_k). A boundary edge has one such share.
double mean_value_half_weight(const Vec3& p_i, const Vec3& p_j, const Vec3& p_k);

/// The mean-value weight of halfedge i → j between its two triangles (p_i, p_j, p_prev) and
/// (p_i, p_j, p_next): (tan(γ/2) + tan(γ'/2)) / ‖p_j − p_i‖ (Floater 2003). Positive for
/// non-degenerate triangles. Defined per halfedge: w_ij ≠ w_ji in general.
double mean_value_weight(const Vec3& p_i, const Vec3& p_j, const Vec3& p_prev, const Vec3& p_next);

/// The cotangents of the corner angles of a triangle given by its edge lengths, `a` opposite
/// corner 0, `b` opposite 1, `c` opposite 2: cot θ = (b² + c² − a²) / (4·area), area by Heron's
/// formula in Kahan's stable ordering.
/// \return ±∞ (or NaN for a right angle) entries when the area is 0, which lengths that violate
///         the triangle inequality are taken to have.
std::array<double, 3> corner_cotangents_from_lengths(double a, double b, double c);

/// An assembled Laplacian and what the assembly met.
struct LaplacianMatrix
{
    Eigen::SparseMatrix<double> L;  ///< #V × #V; its pattern is always the diagonal plus both
                                    ///< directions of every edge (V + 2E entries), even where a
                                    ///< weight is zero, so the pattern depends on connectivity alone
    int degenerate_triangles = 0;   ///< triangles skipped as degenerate
    int negative_weights = 0;       ///< cotangent edges with a negative weight (before clamping)
    int flips = 0;                  ///< IntrinsicDelaunay: edges flipped
    VertexIndices zero_rows;        ///< vertices with no incident weight (isolated vertices, or
                                    ///< all incident triangles degenerate): their row is all zero
};

/// Assembles the Laplacian of `mesh` (see the file comment for the convention).
/// \throw InvalidInput if `options.degenerate` is Error and a triangle is degenerate.
LaplacianMatrix laplacian_matrix(const Mesh& mesh, const LaplacianOptions& options = {});

}  // namespace lapdeform
