#include <lapdeform/errors.h>
#include <lapdeform/transform.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>

namespace lapdeform {

HandleTransform HandleTransform::rotation(const Vec3& axis, double degrees, const Vec3& pivot,
                                          const Vec3& translation)
{
    const double length = axis.norm();
    if (!(length > 0.0) || !std::isfinite(length) || !std::isfinite(degrees))
        throw InvalidInput("HandleTransform::rotation: the axis must be a finite non-zero vector "
                           "and the angle finite");
    HandleTransform t;
    t.linear = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis / length).toRotationMatrix();
    t.pivot = pivot;
    t.translation = translation;
    return t;
}

PolarDecomposition polar_decomposition(const Mat3& A)
{
    const Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 U = svd.matrixU();
    Vec3 sigma = svd.singularValues();
    const Mat3& V = svd.matrixV();
    // Make U·Vᵀ a proper rotation: flip the direction of the smallest singular value.
    if ((U * V.transpose()).determinant() < 0.0)
    {
        U.col(2) = -U.col(2);
        sigma(2) = -sigma(2);
    }
    return {U * V.transpose(), V * sigma.asDiagonal() * V.transpose()};
}

LinearBlend::LinearBlend(const Mat3& A, Interpolation interpolation)
    : A_(A), interpolation_(interpolation)
{
    if (interpolation_ == Interpolation::Slerp)
    {
        const PolarDecomposition polar = polar_decomposition(A);
        rotation_ = Eigen::Quaterniond(polar.rotation);
        stretch_ = polar.stretch;
    }
}

Mat3 LinearBlend::operator()(double s) const
{
    const Mat3 I = Mat3::Identity();
    if (interpolation_ == Interpolation::MatrixBlend)
        return s * A_ + (1.0 - s) * I;
    return Eigen::Quaterniond::Identity().slerp(s, rotation_).toRotationMatrix() *
           ((1.0 - s) * I + s * stretch_);
}

Mat3 blend_linear(const Mat3& A, double s, Interpolation interpolation)
{
    return LinearBlend(A, interpolation)(s);
}

std::vector<Mat3> propagate(const Mat3& A, const std::vector<double>& strengths,
                            Interpolation interpolation)
{
    const LinearBlend blend(A, interpolation);
    std::vector<Mat3> T(strengths.size());
    for (std::size_t i = 0; i < strengths.size(); ++i)
        T[i] = blend(strengths[i]);
    return T;
}

HandleTransform partial_transform(const HandleTransform& transform, double u,
                                  Interpolation interpolation)
{
    HandleTransform t = transform;
    t.linear = blend_linear(transform.linear, u, interpolation);
    t.translation = u * transform.translation;
    return t;
}

}  // namespace lapdeform
