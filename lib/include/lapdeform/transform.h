#pragma once
/// \file transform.h
/// The handle's transform and its propagation to per-vertex transforms T_i (METHOD.md §1 step 5
/// and §2).

#include <lapdeform/types.h>

#include <Eigen/Geometry>

#include <vector>

namespace lapdeform {

/// An affine handle transform q = A (p − c) + c + t: the linear map A about the pivot c, then the
/// translation t. The report's edits are rotations about an axis through the origin.
struct HandleTransform
{
    Mat3 linear = Mat3::Identity();   ///< A (a rotation, or any invertible linear map)
    Vec3 pivot = Vec3::Zero();        ///< c
    Vec3 translation = Vec3::Zero();  ///< t

    /// A rotation by `degrees` about `axis` through `pivot`, followed by `translation`.
    /// \throw InvalidInput when `axis` is zero or not finite.
    static HandleTransform rotation(const Vec3& axis, double degrees, const Vec3& pivot = Vec3::Zero(),
                                    const Vec3& translation = Vec3::Zero());

    /// \return A (p − c) + c + t.
    Vec3 apply(const Vec3& p) const { return linear * (p - pivot) + pivot + translation; }
};

/// How a vertex of strength s blends the handle's linear map A with the identity.
enum class Interpolation
{
    MatrixBlend,  ///< T = s·A + (1 − s)·I: the report's blend; it shrinks details where 0 < s < 1
    Slerp,        ///< A = R·S (polar decomposition); T = slerp(I, R, s) · ((1 − s)·I + s·S):
                  ///< rotation by quaternion slerp, stretch linearly (Yu et al. 2004; the paper)
};

/// The polar decomposition A = R·S, R a rotation (det +1), S symmetric.
struct PolarDecomposition
{
    Mat3 rotation;
    Mat3 stretch;
};

/// \return the polar decomposition of `A`, computed by SVD.
/// \pre det A > 0 (an orientation-preserving map)
PolarDecomposition polar_decomposition(const Mat3& A);

/// The blend from I (s = 0) to A (s = 1), with A's polar decomposition computed once for all
/// the strengths it is evaluated at.
class LinearBlend
{
  public:
    LinearBlend(const Mat3& A, Interpolation interpolation);

    /// \return the linear map a vertex of strength `s` takes.
    Mat3 operator()(double s) const;

  private:
    Mat3 A_;
    Interpolation interpolation_;
    Eigen::Quaterniond rotation_ = Eigen::Quaterniond::Identity();  // R of A = R·S (slerp only)
    Mat3 stretch_ = Mat3::Identity();                               // S of A = R·S (slerp only)
};

/// The linear map that a vertex of strength `s` takes: I at s = 0, A at s = 1.
Mat3 blend_linear(const Mat3& A, double s, Interpolation interpolation);

/// Per-vertex transforms T_i = blend_linear(A, s_i) for every strength s_i.
/// \return strengths.size() matrices.
std::vector<Mat3> propagate(const Mat3& A, const std::vector<double>& strengths,
                            Interpolation interpolation);

/// The transform a fraction `u` of the way from the identity to `transform`: the linear part by
/// `blend_linear`, the translation by u·t, same pivot. Gives the poses of an animation.
HandleTransform partial_transform(const HandleTransform& transform, double u,
                                  Interpolation interpolation);

}  // namespace lapdeform
