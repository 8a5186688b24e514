// The curve-editing session: curves as the handle of a `Deformer`, one factorisation per curve
// set, one solve per set of targets.

#include "detail/curve_labels.h"
#include "detail/progress_scope.h"

#include <lapdeform/curve.h>
#include <lapdeform/errors.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lapdeform {

namespace {

const CurveOptions& checked(const CurveOptions& options)
{
    const CurveTransformOptions& t = options.transforms;
    if (!(t.min_scale > 0.0) || !(t.max_scale >= t.min_scale) || !std::isfinite(t.max_scale))
        throw InvalidInput("the curve's scale range must satisfy 0 < min_scale <= max_scale "
                           "(finite)");
    return options;
}

}  // namespace

CurveDeformer::CurveDeformer(const Mesh& mesh, const CurveOptions& options, ProgressSink* progress)
    : options_(checked(options)), progress_(progress), deformer_(mesh, options.deformation, progress)
{
}

void CurveDeformer::set_curves(const std::vector<VertexIndices>& curves, const VertexIndices& fixed)
{
    for (std::size_t c = 0; c < curves.size(); ++c)
        if (curves[c].size() < 2)
            throw InvalidInput("curve " + std::to_string(c) + " has " +
                               std::to_string(curves[c].size()) + " vertices (a curve needs 2)");
    VertexIndices handle;
    for (const VertexIndices& curve : curves)
        handle.insert(handle.end(), curve.begin(), curve.end());
    // A fixed set that reaches a curve (a group sharing its first ring) yields the curve's
    // vertices: they follow the curve.
    std::vector<char> on_curve(deformer_.mesh().n_vertices(), 0);
    for (int i : handle)
        if (i >= 0 && i < static_cast<int>(on_curve.size()))
            on_curve[static_cast<std::size_t>(i)] = 1;
    VertexIndices held;
    for (int i : fixed)
        if (i < 0 || i >= static_cast<int>(on_curve.size()) || !on_curve[static_cast<std::size_t>(i)])
            held.push_back(i);
    CurveField field = detail::curve_labels(deformer_.mesh(), curves, held);
    // A failed factorisation leaves the deformer without constraints, and so this session.
    curves_.clear();
    deformer_.set_constraints(handle, held);
    field.strength = deformer_.strength();  // the curves' union as handle: curve_field's strength
    const Positions& P = deformer_.rest_positions();
    const auto rows_of = [&P](const VertexIndices& ids) {
        Positions rows(static_cast<Eigen::Index>(ids.size()), 3);
        for (std::size_t k = 0; k < ids.size(); ++k)
            rows.row(static_cast<Eigen::Index>(k)) = P.row(ids[k]);
        return rows;
    };
    rest_.clear();
    for (const VertexIndices& curve : curves)
        rest_.push_back(rows_of(curve));
    fixed_targets_ = rows_of(deformer_.fixed());
    curves_ = curves;
    field_ = std::move(field);
    ++statistics_.factorizations;
}

void CurveDeformer::set_refinement(int iterations, double tolerance)
{
    deformer_.set_refinement(iterations, tolerance);
    options_.deformation.rotation_iterations = iterations;
    options_.deformation.rotation_tolerance = tolerance;
}

void CurveDeformer::check_targets(std::size_t count, const char* function) const
{
    if (curves_.empty())
        throw InvalidInput(std::string("no curves to ") + function +
                           " (call set_curves first, or it failed)");
    if (count != curves_.size())
        throw InvalidInput(std::to_string(count) + " targets for " +
                           std::to_string(curves_.size()) + " curves (one target per curve)");
}

CurvePose CurveDeformer::pose(const std::vector<Polyline>& targets) const
{
    check_targets(targets.size(), "pose");
    std::vector<Positions> q(curves_.size());
    std::vector<char> screen(curves_.size());
    for (std::size_t c = 0; c < curves_.size(); ++c)
    {
        try
        {
            q[c] = curve_targets(rest_[c], targets[c], options_.view);
        }
        catch (const InvalidInput& e)
        {
            throw InvalidInput("curve " + std::to_string(c) + ": " + e.what());
        }
        screen[c] = targets[c].cols() == 2;
    }
    return solve(q, screen);
}

CurvePose CurveDeformer::pose_points(const std::vector<Polyline>& points) const
{
    check_targets(points.size(), "pose by points");
    std::vector<Positions> q(curves_.size());
    std::vector<char> screen(curves_.size());
    for (std::size_t c = 0; c < curves_.size(); ++c)
    {
        const Positions& rest = rest_[c];
        const Polyline& p = points[c];
        const std::string name = "curve " + std::to_string(c);
        if (p.rows() != rest.rows() || (p.cols() != 2 && p.cols() != 3))
            throw InvalidInput(name + " has " + std::to_string(rest.rows()) +
                               " vertices, its points are " + std::to_string(p.rows()) + " x " +
                               std::to_string(p.cols()) +
                               " (one point of 2 or 3 coordinates "
                               "per vertex)");
        for (Eigen::Index k = 0; k < p.rows(); ++k)
            if (!p.row(k).allFinite())
                throw InvalidInput(name + ": point " + std::to_string(k) + " is not finite");
        screen[c] = p.cols() == 2;
        q[c] = screen[c] ? options_.view.lift(p, rest) : Positions(p);
    }
    return solve(q, screen);
}

CurvePose CurveDeformer::solve(const std::vector<Positions>& q,
                               const std::vector<char>& screen) const
{
    std::vector<std::vector<HandleTransform>> local(curves_.size());
    CurvePose out;
    out.targets.resize(static_cast<Eigen::Index>(deformer_.handle().size()), 3);
    Eigen::Index row = 0;
    for (std::size_t c = 0; c < curves_.size(); ++c)
    {
        const std::optional<ScreenPlane> plane =
            screen[c] ? std::optional<ScreenPlane>(options_.view) : std::nullopt;
        local[c] = curve_transforms(rest_[c], q[c], plane, options_.transforms);
        out.targets.middleRows(row, q[c].rows()) = q[c];
        row += q[c].rows();
    }
    const std::vector<Mat3> transforms =
        propagate_curve_transforms(field_, local, options_.deformation.interpolation);
    out.positions = deformer_.deform(transforms, out.targets, fixed_targets_, &out.statistics);

    const VertexIndices& handle = deformer_.handle();
    double sum = 0.0;
    for (std::size_t k = 0; k < handle.size(); ++k)
    {
        const double e =
            (out.positions.row(handle[k]) - out.targets.row(static_cast<Eigen::Index>(k))).norm();
        out.max_error = std::max(out.max_error, e);
        sum += e * e;
    }
    out.rms_error = std::sqrt(sum / static_cast<double>(handle.size()));
    ++statistics_.poses;
    return out;
}

void CurveDeformer::retarget(const std::vector<std::vector<Polyline>>& frames,
                             const std::function<void(std::size_t, const CurvePose&)>& each,
                             CurveMatch match) const
{
    detail::ProgressScope phase(progress_, Phase::Frames, static_cast<std::int64_t>(frames.size()));
    for (std::size_t k = 0; k < frames.size(); ++k)
    {
        each(k, match == CurveMatch::Vertices ? pose_points(frames[k]) : pose(frames[k]));
        phase.advance(static_cast<double>(k + 1) / static_cast<double>(frames.size()));
    }
    phase.finish({{"frames", static_cast<double>(frames.size())}});
}

CurvePose curve_deform(const Mesh& mesh, const std::vector<VertexIndices>& curves,
                       const std::vector<Polyline>& targets, const VertexIndices& fixed,
                       const CurveOptions& options)
{
    CurveDeformer session(mesh, options);
    session.set_curves(curves, fixed);
    return session.pose(targets);
}

}  // namespace lapdeform
