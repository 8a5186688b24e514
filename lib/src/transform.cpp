#include <lapdeform/errors.h>
#include <lapdeform/transform.h>

#include <Eigen/SVD>

#include <cmath>
#include <string>

namespace lapdeform {

HandleTransform HandleTransform::rotation_about(const Vec3& axis, double degrees,
                                                const Vec3& pivot, const Vec3& translation)
{
    const double length = axis.stableNorm();
    if (!(length > 0.0) || !std::isfinite(length) || !std::isfinite(degrees) ||
        !pivot.allFinite() || !translation.allFinite())
        throw InvalidInput("the rotation's axis must be a finite non-zero "
                           "vector, the angle, pivot and translation finite");
    HandleTransform t;
    t.rotation = Eigen::AngleAxisd(degrees * EIGEN_PI / 180.0, axis / length);
    t.pivot = pivot;
    t.translation = translation;
    return t;
}

HandleTransform HandleTransform::from_linear(const Mat3& A, const Vec3& pivot,
                                             const Vec3& translation)
{
    if (!A.allFinite() || !(A.determinant() > 0.0))
        throw InvalidInput("the handle's linear map must be finite with a "
                           "positive determinant (no reflection)");
    const PolarDecomposition polar = polar_decomposition(A);
    HandleTransform t;
    t.rotation = Eigen::AngleAxisd(polar.rotation);
    t.stretch = polar.stretch;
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

Mat3 procrustes_rotation(const Mat3& S)
{
    const Eigen::JacobiSVD<Mat3> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 U = svd.matrixU();
    const Mat3& V = svd.matrixV();
    Mat3 R = V * U.transpose();
    if (R.determinant() < 0.0)
    {
        // JacobiSVD sorts the singular values in decreasing order, so column 2 is the direction
        // the data supports least: flipping it costs the least.
        U.col(2) = -U.col(2);
        R = V * U.transpose();
    }
    return R;
}

std::vector<Mat3> fit_rotations(const RotationWeights& weights, const Positions& rest,
                                const Positions& current)
{
    const Eigen::Index n = weights.rows();
    if (weights.cols() != n || rest.rows() != n || current.rows() != n)
        throw InvalidInput(std::to_string(weights.rows()) + " × " +
                           std::to_string(weights.cols()) + " weights for " +
                           std::to_string(rest.rows()) + " rest and " +
                           std::to_string(current.rows()) + " current positions");
    std::vector<Mat3> R(static_cast<std::size_t>(n), Mat3::Identity());
    for (Eigen::Index i = 0; i < n; ++i)
    {
        Mat3 covariance = Mat3::Zero();
        bool weighted = false;
        for (RotationWeights::InnerIterator it(weights, i); it; ++it)
        {
            if (it.col() == i || !(it.value() > 0.0))
                continue;
            const Vec3 e = (rest.row(i) - rest.row(it.col())).transpose();
            const Vec3 e_current = (current.row(i) - current.row(it.col())).transpose();
            covariance.noalias() += it.value() * e * e_current.transpose();
            weighted = true;
        }
        if (weighted)
            R[static_cast<std::size_t>(i)] = procrustes_rotation(covariance);
    }
    return R;
}

LinearBlend::LinearBlend(const HandleTransform& transform, Interpolation interpolation)
    : transform_(transform), A_(transform.linear()), interpolation_(interpolation)
{
}

Mat3 LinearBlend::operator()(double s) const
{
    const Mat3 I = Mat3::Identity();
    // The ends, which the formulas below give exactly too, without their sine and cosine: the
    // handle and the fixed set (often a fifth of an edit's vertices) sit there.
    if (s == 0.0)
        return I;
    if (s == 1.0)
        return A_;
    if (interpolation_ == Interpolation::MatrixBlend)
        return s * A_ + (1.0 - s) * I;
    const Eigen::AngleAxisd R(s * transform_.rotation.angle(), transform_.rotation.axis());
    return R.toRotationMatrix() * ((1.0 - s) * I + s * transform_.stretch);
}

std::vector<Mat3> propagate(const HandleTransform& transform, const std::vector<double>& strengths,
                            Interpolation interpolation)
{
    const LinearBlend blend(transform, interpolation);
    std::vector<Mat3> T(strengths.size());
    for (std::size_t i = 0; i < strengths.size(); ++i)
        T[i] = blend(strengths[i]);
    return T;
}

HandleTransform partial_transform(const HandleTransform& transform, double u)
{
    HandleTransform t = transform;
    t.rotation.angle() = u * transform.rotation.angle();
    t.stretch = (1.0 - u) * Mat3::Identity() + u * transform.stretch;
    t.translation = u * transform.translation;
    return t;
}

}  // namespace lapdeform
