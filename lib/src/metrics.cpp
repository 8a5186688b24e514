#include <lapdeform/bvh.h>
#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>
#include <lapdeform/metrics.h>
#include <lapdeform/transform.h>

#include "detail/signed_volume.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace lapdeform {

namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

Vec3 row(const Positions& x, int i) { return x.row(i).transpose(); }

std::array<int, 3> face_vertices(const Mesh& mesh, Mesh::FaceHandle f)
{
    std::array<int, 3> v;
    auto it = mesh.cfv_iter(f);
    for (int k = 0; k < 3; ++k, ++it)
        v[k] = it->idx();
    return v;
}

void check_rows(const Mesh& rest, const Positions& deformed)
{
    if (deformed.rows() != static_cast<Eigen::Index>(rest.n_vertices()))
        throw InvalidInput("the deformed positions have " +
                           std::to_string(deformed.rows()) + " rows, the mesh has " +
                           std::to_string(rest.n_vertices()) + " vertices");
}

// The reference operator, unnormalised so that L(i, j) = −w_ij and L(i, i) = Σ_j w_ij; its
// `negative_weights` counts the negative cotangent weights before they were clamped.
LaplacianMatrix reference_laplacian(const Mesh& rest, const MetricsOptions& options)
{
    LaplacianOptions reference;
    reference.weighting = Weighting::Cotangent;
    reference.normalization = Normalization::None;
    reference.clamp_negative = true;
    reference.degenerate = DegenerateTriangles::Skip;
    reference.degenerate_tolerance = options.degenerate_tolerance;
    return laplacian_matrix(rest, reference);
}

// Everything that needs the per-vertex rotations, from one sweep over the vertices.
struct RotationFit
{
    std::vector<Mat3> rotations;
    double arap_energy = 0.0;
    double detail_residual = 0.0;
};

RotationFit fit_reference_rotations(const Eigen::SparseMatrix<double>& L, const Positions& P,
                                    const Positions& X)
{
    using Iterator = Eigen::SparseMatrix<double>::InnerIterator;
    const int n = static_cast<int>(L.cols());
    RotationFit fit;
    fit.rotations.resize(n);
    double energy = 0.0;
    double energy_scale = 0.0;
    double residual = 0.0;
    double detail = 0.0;
    for (int i = 0; i < n; ++i)
    {
        // L is symmetric, so column i holds the weights of row i: L(j, i) = L(i, j) = −w_ij.
        Mat3 S = Mat3::Zero();
        for (Iterator it(L, i); it; ++it)
            if (it.row() != i)
                S += -it.value() * (row(P, i) - row(P, it.row())) *
                     (row(X, i) - row(X, it.row())).transpose();
        const Mat3 R = procrustes_rotation(S);
        fit.rotations[i] = R;

        double weight_sum = 0.0;
        Vec3 delta = Vec3::Zero();
        Vec3 delta_deformed = Vec3::Zero();
        for (Iterator it(L, i); it; ++it)
        {
            if (it.row() == i)
                continue;
            const double w = -it.value();
            const Vec3 e = row(P, i) - row(P, it.row());
            const Vec3 e_deformed = row(X, i) - row(X, it.row());
            energy += w * (e_deformed - R * e).squaredNorm();
            energy_scale += w * e.squaredNorm();
            weight_sum += w;
            delta += w * e;
            delta_deformed += w * e_deformed;
        }
        if (weight_sum > 0.0)
        {
            // The row-normalised operator divides both δ_i and δ'_i by Σ_j w_ij.
            residual += (delta_deformed - R * delta).squaredNorm() / (weight_sum * weight_sum);
            detail += delta.squaredNorm() / (weight_sum * weight_sum);
        }
    }
    fit.arap_energy = energy_scale > 0.0 ? energy / energy_scale : 0.0;
    fit.detail_residual = detail > 0.0 ? std::sqrt(residual / detail) : 0.0;
    return fit;
}

double volume(const Mesh& mesh, const Positions& x)
{
    return detail::six_signed_volume(x, triangles_of(mesh)) / 6.0;
}

// The edges that have a non-degenerate triangle: the only ones with a defined cotangent weight.
int weighted_edges(const Mesh& mesh, const Positions& P, double tolerance)
{
    std::vector<bool> weighted(mesh.n_edges(), false);
    for (auto f : mesh.faces())
    {
        const auto v = face_vertices(mesh, f);
        if (!is_degenerate_triangle(row(P, v[0]), row(P, v[1]), row(P, v[2]), tolerance))
            for (auto e : mesh.fe_range(f))
                weighted[e.idx()] = true;
    }
    return static_cast<int>(std::count(weighted.begin(), weighted.end(), true));
}

double share(int count, int total) { return total > 0 ? static_cast<double>(count) / total : 0.0; }

}  // namespace

std::array<double, 3> corner_angles(const Vec3& p0, const Vec3& p1, const Vec3& p2)
{
    const auto angle = [](const Vec3& u, const Vec3& v) {
        return std::atan2(u.cross(v).norm(), u.dot(v));
    };
    return {angle(p1 - p0, p2 - p0), angle(p2 - p1, p0 - p1), angle(p0 - p2, p1 - p2)};
}

bool is_closed(const Mesh& mesh)
{
    if (mesh.n_faces() == 0)
        return false;
    for (auto h : mesh.halfedges())
        if (mesh.is_boundary(h))
            return false;
    return true;
}

double signed_volume(const Mesh& mesh, const Positions& x)
{
    check_rows(mesh, x);
    return volume(mesh, x);
}

double signed_volume(const Mesh& mesh) { return volume(mesh, positions(mesh)); }

Eigen::VectorXd swept_volumes(const Mesh& mesh, const Positions& before, const Positions& after)
{
    check_rows(mesh, before);
    check_rows(mesh, after);
    Eigen::VectorXd swept(static_cast<Eigen::Index>(mesh.n_faces()));
    for (auto f : mesh.faces())
    {
        const auto v = face_vertices(mesh, f);
        const Vec3 p0 = row(before, v[0]);
        const Vec3 d0 = row(after, v[0]) - p0;
        const Vec3 d1 = row(after, v[1]) - row(before, v[1]);
        const Vec3 d2 = row(after, v[2]) - row(before, v[2]);
        const Vec3 e1 = row(before, v[1]) - p0, e2 = row(before, v[2]) - p0;
        const Vec3 g1 = d1 - d0, g2 = d2 - d0;
        // ∫₀¹ of twice the area vector, (e₁ + t g₁) × (e₂ + t g₂), dotted with three times the
        // mean velocity, over 6.
        const Vec3 area = e1.cross(e2) + 0.5 * (e1.cross(g2) + g1.cross(e2)) + g1.cross(g2) / 3.0;
        swept(f.idx()) = area.dot(d0 + d1 + d2) / 6.0;
    }
    return swept;
}

double negative_cotangent_share(const Mesh& mesh, const MetricsOptions& options)
{
    return share(reference_laplacian(mesh, options).negative_weights,
                 weighted_edges(mesh, positions(mesh), options.degenerate_tolerance));
}

std::vector<Mat3> arap_rotations(const Mesh& rest, const Positions& deformed,
                                 const MetricsOptions& options)
{
    check_rows(rest, deformed);
    return fit_reference_rotations(reference_laplacian(rest, options).L, positions(rest), deformed).rotations;
}

double arap_energy(const Mesh& rest, const Positions& deformed, const MetricsOptions& options)
{
    check_rows(rest, deformed);
    return fit_reference_rotations(reference_laplacian(rest, options).L, positions(rest), deformed)
        .arap_energy;
}

DeformationMetrics measure_deformation(const Mesh& rest, const Positions& deformed,
                                       const VertexIndices& handle, const Positions& handle_targets,
                                       const MetricsOptions& options)
{
    check_rows(rest, deformed);
    if (handle_targets.rows() != static_cast<Eigen::Index>(handle.size()))
        throw InvalidInput(std::to_string(handle_targets.rows()) +
                           " handle targets for " + std::to_string(handle.size()) +
                           " handle vertices");
    const int n = static_cast<int>(rest.n_vertices());
    for (int v : handle)
        if (v < 0 || v >= n)
            throw InvalidInput("handle vertex " + std::to_string(v) +
                               " is out of range (the mesh has " + std::to_string(n) +
                               " vertices)");
    const Positions P = positions(rest);
    const double diagonal = n > 0 ? (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm() : 0.0;
    if (!(diagonal > 0.0))
        throw InvalidInput("the rest mesh's bounding box has a zero diagonal, "
                           "so errors relative to it are undefined");

    DeformationMetrics m;

    double squared_error = 0.0;
    for (std::size_t k = 0; k < handle.size(); ++k)
    {
        const double error = (deformed.row(handle[k]) - handle_targets.row(k)).norm();
        m.handle_error_max = std::max(m.handle_error_max, error);
        squared_error += error * error;
    }
    m.handle_error_max /= diagonal;
    if (!handle.empty())
        m.handle_error_rms = std::sqrt(squared_error / handle.size()) / diagonal;

    const LaplacianMatrix reference = reference_laplacian(rest, options);
    const RotationFit fit = fit_reference_rotations(reference.L, P, deformed);
    m.detail_residual = fit.detail_residual;
    m.arap_energy = fit.arap_energy;
    m.negative_cotangent_share =
        share(reference.negative_weights, weighted_edges(rest, P, options.degenerate_tolerance));

    if (is_closed(rest))
    {
        const double rest_volume = volume(rest, P);
        if (rest_volume != 0.0)
            m.volume_ratio = volume(rest, deformed) / rest_volume;
    }

    double area_sum = 0.0;
    int area_count = 0;
    double angle_sum = 0.0;
    int angle_count = 0;
    for (auto f : rest.faces())
    {
        const auto v = face_vertices(rest, f);
        const Vec3 p0 = row(P, v[0]), p1 = row(P, v[1]), p2 = row(P, v[2]);
        if (is_degenerate_triangle(p0, p1, p2, options.degenerate_tolerance))
            continue;
        const Vec3 x0 = row(deformed, v[0]), x1 = row(deformed, v[1]), x2 = row(deformed, v[2]);

        const auto angles = corner_angles(p0, p1, p2);
        const auto deformed_angles = corner_angles(x0, x1, x2);
        for (int k = 0; k < 3; ++k)
            angle_sum += std::abs(deformed_angles[k] - angles[k]);
        angle_count += 3;

        const Vec3 normal = (p1 - p0).cross(p2 - p0);
        const Vec3 deformed_normal = (x1 - x0).cross(x2 - x0);
        const double deformed_area = deformed_normal.norm();
        if (deformed_area == 0.0)
        {
            ++m.collapsed_triangles;
            continue;
        }
        const double distortion = std::abs(std::log(deformed_area / normal.norm()));
        m.area_distortion_max = std::max(m.area_distortion_max, distortion);
        area_sum += distortion;
        ++area_count;

        const Mat3 turn = fit.rotations[v[0]] + fit.rotations[v[1]] + fit.rotations[v[2]];
        if (deformed_normal.dot(turn * normal) < 0.0)
            ++m.flipped_triangles;
    }
    if (area_count > 0)
        m.area_distortion_mean = area_sum / area_count;
    if (angle_count > 0)
        m.angle_distortion_mean_degrees = kDegreesPerRadian * angle_sum / angle_count;

    double edge_sum = 0.0;
    int edge_count = 0;
    for (auto e : rest.edges())
    {
        const int a = e.v0().idx();
        const int b = e.v1().idx();
        const double length = (P.row(a) - P.row(b)).norm();
        if (length == 0.0)
            continue;
        const double distortion = std::abs((deformed.row(a) - deformed.row(b)).norm() / length - 1.0);
        m.edge_distortion_max = std::max(m.edge_distortion_max, distortion);
        edge_sum += distortion;
        ++edge_count;
    }
    if (edge_count > 0)
        m.edge_distortion_mean = edge_sum / edge_count;
    return m;
}

const std::vector<MetricColumn>& metric_columns()
{
    using M = const DeformationMetrics&;
    static const std::vector<MetricColumn> columns{
        {"handle_rms", "RMS handle error / bbox diagonal", [](M m) { return m.handle_error_rms; }},
        {"handle_max", "max handle error / bbox diagonal", [](M m) { return m.handle_error_max; }},
        {"detail", "detail residual (clamped-cotangent reference, rotation-aware), relative",
         [](M m) { return m.detail_residual; }},
        {"volume", "volume ratio V'/V (n/a: open mesh)",
         [](M m)
         { return m.volume_ratio ? *m.volume_ratio : std::numeric_limits<double>::quiet_NaN(); }},
        {"edge_mean", "mean |l'/l - 1|", [](M m) { return m.edge_distortion_mean; }},
        {"edge_max", "max |l'/l - 1|", [](M m) { return m.edge_distortion_max; }},
        {"area_mean", "mean |log A'/A|", [](M m) { return m.area_distortion_mean; }},
        {"area_max", "max |log A'/A|", [](M m) { return m.area_distortion_max; }},
        {"angle_deg", "mean angle change, degrees",
         [](M m) { return m.angle_distortion_mean_degrees; }},
        {"arap", "ARAP energy / sum w |e|^2", [](M m) { return m.arap_energy; }},
        {"flipped", "triangles turned over",
         [](M m) { return static_cast<double>(m.flipped_triangles); }, true},
        {"collapsed", "triangles of area 0 after the deformation",
         [](M m) { return static_cast<double>(m.collapsed_triangles); }, true, false},
        {"negative_cotangent_share", "share of the rest mesh's negative cotangent weights",
         [](M m) { return m.negative_cotangent_share; }, false, false},
    };
    return columns;
}

}  // namespace lapdeform
