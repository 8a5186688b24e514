#pragma once
/// \file transform.h
/// The handle's transform and its propagation to per-vertex transforms T_i
/// (docs/method.md#transforms), and the local step that fits them to a deformed shape instead
/// (docs/method.md#rotation-refinement).

#include <lapdeform/types.h>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include <vector>

namespace lapdeform {

/// An affine handle transform q = R·S·(p − c) + c + t: a stretch S and a rotation R about the
/// pivot c, then the translation t. The rotation is kept as an axis and an angle, so turns of
/// more than 180° (and whole turns) interpolate the way they were asked for. The report's
/// edits are rotations about an axis through the origin.
struct HandleTransform
{
    Eigen::AngleAxisd rotation{0.0, Vec3::UnitX()};  ///< R, angle in radians, any magnitude
    Mat3 stretch = Mat3::Identity();                 ///< S, symmetric positive definite
    Vec3 pivot = Vec3::Zero();                       ///< c
    Vec3 translation = Vec3::Zero();                 ///< t

    /// A rotation by `degrees` about `axis` through `pivot`, followed by `translation`.
    /// \throw InvalidInput when `axis` is zero or not finite, or `degrees` is not finite.
    static HandleTransform rotation_about(const Vec3& axis, double degrees,
                                          const Vec3& pivot = Vec3::Zero(),
                                          const Vec3& translation = Vec3::Zero());

    /// The transform with linear part `A` = R·S (its polar decomposition, rotation angle in
    /// [0, π]) about `pivot`, then `translation`.
    /// \throw InvalidInput when det A ≤ 0 (a reflection or a singular map) or A is not finite.
    static HandleTransform from_linear(const Mat3& A, const Vec3& pivot = Vec3::Zero(),
                                       const Vec3& translation = Vec3::Zero());

    /// \return A = R·S.
    Mat3 linear() const { return rotation.toRotationMatrix() * stretch; }

    /// \return A (p − c) + c + t.
    Vec3 apply(const Vec3& p) const { return linear() * (p - pivot) + pivot + translation; }
};

/// How a vertex of strength s blends the handle's linear map A = R·S with the identity
/// (docs/method.md#matrix-blend, docs/method.md#slerp).
enum class Interpolation
{
    MatrixBlend,  ///< T = s·A + (1 − s)·I: the report's blend; it shrinks details where 0 < s < 1
    Slerp,        ///< T = R(s·θ) · ((1 − s)·I + s·S): the rotation angle interpolated about the
                  ///< fixed axis (a slerp from I), the stretch linearly (Yu et al. 2004; the paper)
};

/// The polar decomposition A = R·S.
struct PolarDecomposition
{
    Mat3 rotation;  ///< R, a rotation (det +1)
    Mat3 stretch;   ///< S, symmetric; positive definite when det A > 0
};

/// \return the polar decomposition of `A`, computed by SVD.
PolarDecomposition polar_decomposition(const Mat3& A);

/// The rotation of a weighted Procrustes problem: for the covariance S = Σ_k w_k e_k e'_kᵀ of
/// vector pairs (e_k, e'_k), the rotation R minimising Σ_k w_k ‖e'_k − R e_k‖², i.e. maximising
/// tr(R S): R = V Uᵀ for the SVD S = U Σ Vᵀ, with the column of U of the smallest singular
/// value negated when that makes det R = −1 (the reflection's cheapest correction), so R is
/// always a rotation.
Mat3 procrustes_rotation(const Mat3& covariance);

/// The edge weights of `fit_rotations`: W(i, j) weighs neighbour j in the fit of point i. Row
/// major, so that a point's neighbours are contiguous; W need not be symmetric.
using RotationWeights = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// The local step of the local/global scheme (Sorkine & Alexa, "As-Rigid-As-Possible Surface
/// Modeling", SGP 2007, §3; Lipman et al., "Differential Coordinates for Interactive Mesh
/// Editing", SMI 2004): for every point i the rotation R_i that best maps its rest edge vectors
/// e_ij = p_i − p_j to the current ones e'_ij = x_i − x_j,
///
///     R_i = argmin_{R ∈ SO(3)} Σ_j W_ij ‖e'_ij − R e_ij‖² = procrustes_rotation(Σ_j W_ij e_ij e'_ijᵀ),
///
/// a weighted Procrustes fit (its sign correction keeps det R_i = +1).
/// Only positive off-diagonal weights count: a negative cotangent weight would reward the
/// distortion of its edge. Exact for a rigid motion of a one-ring that spans a plane or more.
/// \param weights N × N weights W (entries on the diagonal or ≤ 0 are ignored)
/// \param rest    N × 3 rest positions P
/// \param current N × 3 current positions x
/// \return N rotations; I for a point without a positive weight
/// \throw InvalidInput when the sizes do not match.
std::vector<Mat3> fit_rotations(const RotationWeights& weights, const Positions& rest,
                                const Positions& current);

/// The per-vertex linear map T(s) of a handle transform: I at s = 0, the handle's A at s = 1.
class LinearBlend
{
  public:
    LinearBlend(const HandleTransform& transform, Interpolation interpolation);

    /// \return T(s) for a vertex of strength `s`.
    Mat3 operator()(double s) const;

  private:
    HandleTransform transform_;
    Mat3 A_;
    Interpolation interpolation_;
};

/// Per-vertex transforms T_i = T(s_i) for every strength s_i (see `LinearBlend`).
/// \param strengths one s_i ∈ [0, 1] per vertex (`StrengthField::strength`)
/// \return strengths.size() matrices, in the order of `strengths`.
std::vector<Mat3> propagate(const HandleTransform& transform, const std::vector<double>& strengths,
                            Interpolation interpolation);

/// The pose a fraction `u` of the way from the identity to `transform`: rotation angle u·θ,
/// stretch (1 − u)·I + u·S, translation u·t, the same axis and pivot. Always a true rotation,
/// whatever the per-vertex interpolation: these are the poses of an animation.
HandleTransform partial_transform(const HandleTransform& transform, double u);

}  // namespace lapdeform
