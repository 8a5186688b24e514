#include "detail/deformation_options.h"
#include "detail/message.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>

#include <cmath>
#include <string>
#include <utility>

namespace lapdeform {

namespace {

void refuse(const char* field, const std::string& reason)
{
    throw InvalidOption("DeformationOptions", field, reason);
}

}  // namespace

DeformationOptions DeformationOptions::report()
{
    DeformationOptions o;
    o.laplacian.weighting = Weighting::Uniform;
    o.laplacian.normalization = Normalization::Row;
    o.strength.distance = DistanceKind::Hops;
    o.strength.falloff.kind = FalloffKind::Linear;
    o.interpolation = Interpolation::MatrixBlend;
    o.solver = SolverKind::LU;
    o.constraints = ConstraintMode::Soft;
    o.handle_weight = 1.0;
    o.fixed_weight = 1.0;
    return o;
}

namespace detail {

void check_refinement(int iterations, double tolerance)
{
    if (iterations < 0)
        refuse("rotation_iterations", "must be at least 0, not " + std::to_string(iterations));
    if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
        refuse("rotation_tolerance", "must be finite and at least 0, not " + shown(tolerance));
}

}  // namespace detail

using detail::check_refinement;
using detail::shown;

void validate(const DeformationOptions& options)
{
    for (const auto& [field, w] : {std::pair{"handle_weight", options.handle_weight},
                                   std::pair{"fixed_weight", options.fixed_weight},
                                   std::pair{"graph_weight", options.graph_weight}})
        if (!(w >= kMinWeight && w <= kMaxWeight))
            refuse(field, "must be in [1e-8, 1e8], not " + shown(w));
    check_refinement(options.rotation_iterations, options.rotation_tolerance);
    if (!solver_available(options.solver))
        refuse("solver", "this lapdeform was built without SuiteSparse (CHOLMOD)");
    const double tolerance = options.laplacian.degenerate_tolerance;
    if (!(tolerance >= 0.0 && tolerance <= 1.0))
        refuse("laplacian.degenerate_tolerance", "must be in [0, 1], not " + shown(tolerance));
    const double far = options.strength.far_region;
    if (!(far > 0.0 && far <= 1.0))
        refuse("strength.far_region", "must be in (0, 1], not " + shown(far));
    const Falloff& falloff = options.strength.falloff;
    if (falloff.kind == FalloffKind::Sigmoid && (!(falloff.sigmoid_slope > 0.0) || !std::isfinite(falloff.sigmoid_offset)))
        refuse("strength.falloff", "the sigmoid's slope A must be positive (the strength falls away from the "
                                   "handle) and its offset finite");
    try
    {
        validate(options.graph);
    }
    catch (const InvalidOption& e)
    {
        refuse(("graph." + e.field()).c_str(), e.reason());
    }
}

void validate(const DeformationOptions& options, const Mesh& mesh)
{
    validate(options);
    if (options.preserve_volume)
    {
        // An open surface bounds no volume: its signed volume would depend on the origin.
        std::size_t boundary = 0;
        for (const auto e : mesh.edges())
            boundary += mesh.is_boundary(e);
        if (boundary > 0)
            refuse("preserve_volume", "the mesh has " + std::to_string(boundary) +
                                          " boundary edges; only a closed mesh has a volume to hold");
    }
}

}  // namespace lapdeform
