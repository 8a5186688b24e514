// A curve's targets by arc length, its local transforms and their propagation to the mesh.

#include <lapdeform/curve.h>
#include <lapdeform/errors.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace lapdeform {

namespace {

// Below this a tangent (a difference of neighbours, relative to the curve's length) has no
// direction: its vertex keeps the identity rotation.
constexpr double kNullTangent = 1e-12;

std::string shape(const Polyline& p)
{
    return std::to_string(p.rows()) + " x " + std::to_string(p.cols());
}

// Neighbour differences of a curve: x_{i+1} − x_{i−1}, one-sided at the ends.
Eigen::MatrixXd tangents(const Eigen::MatrixXd& x)
{
    const Eigen::Index n = x.rows();
    Eigen::MatrixXd t(n, x.cols());
    for (Eigen::Index i = 0; i < n; ++i)
        t.row(i) = x.row(std::min(i + 1, n - 1)) - x.row(std::max<Eigen::Index>(i - 1, 0));
    return t;
}

// The length about vertex i: the curve's segments on either side of it (one at the ends).
double length_about(const Eigen::MatrixXd& x, Eigen::Index i)
{
    const Eigen::Index n = x.rows();
    double l = 0.0;
    if (i > 0)
        l += (x.row(i) - x.row(i - 1)).norm();
    if (i + 1 < n)
        l += (x.row(i + 1) - x.row(i)).norm();
    return l;
}

}  // namespace

std::vector<double> arc_lengths(const Polyline& polyline)
{
    std::vector<double> s(static_cast<std::size_t>(polyline.rows()), 0.0);
    for (Eigen::Index j = 1; j < polyline.rows(); ++j)
        s[j] = s[j - 1] + (polyline.row(j) - polyline.row(j - 1)).norm();
    return s;
}

Polyline resample_by_arc_length(const Polyline& polyline, const std::vector<double>& s)
{
    if (polyline.rows() < 2)
        throw InvalidInput("a polyline needs at least 2 points, got " +
                           std::to_string(polyline.rows()));
    if (!polyline.allFinite())
        throw InvalidInput("a polyline point is not finite");
    const std::vector<double> length = arc_lengths(polyline);
    const double total = length.back();
    Polyline out(static_cast<Eigen::Index>(s.size()), polyline.cols());
    for (std::size_t k = 0; k < s.size(); ++k)
    {
        if (!std::isfinite(s[k]))
            throw InvalidInput("arc length " + std::to_string(k) +
                               " is not finite");
        const double sk = std::clamp(s[k], 0.0, total);
        // The first segment of positive length that ends at or beyond sk.
        const auto it = std::lower_bound(length.begin() + 1, length.end(), sk);
        const Eigen::Index j = (it == length.end() ? length.end() - 1 : it) - length.begin() - 1;
        const double segment = length[j + 1] - length[j];
        const double t = segment > 0.0 ? (sk - length[j]) / segment : 0.0;
        // The polyline's own points exactly where s lands on them.
        if (t == 0.0)
            out.row(static_cast<Eigen::Index>(k)) = polyline.row(j);
        else if (t == 1.0)
            out.row(static_cast<Eigen::Index>(k)) = polyline.row(j + 1);
        else
            out.row(static_cast<Eigen::Index>(k)) =
                polyline.row(j) + t * (polyline.row(j + 1) - polyline.row(j));
    }
    return out;
}

Positions ScreenPlane::lift(const Polyline& points, const Positions& depths) const
{
    Positions lifted(points.rows(), 3);
    for (Eigen::Index i = 0; i < points.rows(); ++i)
        lifted.row(i) = lift(points.row(i).transpose(), towards.dot(depths.row(i).transpose())).transpose();
    return lifted;
}

Positions curve_targets(const Positions& rest, const Polyline& target, const ScreenPlane& view)
{
    if (target.rows() < 2 || (target.cols() != 2 && target.cols() != 3))
        throw InvalidInput(
            "a target needs at least 2 points of 2 or 3 coordinates, got " +
            shape(target));
    if (!target.allFinite())
        for (Eigen::Index j = 0; j < target.rows(); ++j)
            if (!target.row(j).allFinite())
                throw InvalidInput("target point " + std::to_string(j) +
                                   " is not finite");
    if (rest.rows() < 2)
        throw InvalidInput("a curve needs at least 2 vertices, got " +
                           std::to_string(rest.rows()));
    const bool screen = target.cols() == 2;
    Eigen::MatrixXd seen(rest.rows(), target.cols()); // the rest curve where the target lives
    for (Eigen::Index i = 0; i < rest.rows(); ++i)
        seen.row(i) = screen ? Eigen::RowVectorXd(view.project(rest.row(i).transpose()).transpose())
                             : Eigen::RowVectorXd(rest.row(i));
    const std::vector<double> s = arc_lengths(seen);
    const double target_length = arc_lengths(target).back();
    if (!(s.back() > 0.0))
        throw InvalidInput(screen ? "the curve has zero length in the view's plane "
                                    "(seen end-on); a 2D target cannot be matched to it"
                                  : "the curve has zero length");
    if (!(target_length > 0.0))
        throw InvalidInput("the target has zero length");
    std::vector<double> along(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        along[i] = s[i] / s.back() * target_length;
    const Polyline q = resample_by_arc_length(target, along);
    if (!screen)
        return q;
    return view.lift(q, rest);
}

std::vector<HandleTransform> curve_transforms(const Positions& rest, const Positions& targets,
                                              const std::optional<ScreenPlane>& screen,
                                              const CurveTransformOptions& options)
{
    if (rest.rows() != targets.rows() || rest.rows() < 2)
        throw InvalidInput(std::to_string(rest.rows()) +
                           " curve points and " + std::to_string(targets.rows()) +
                           " targets (at least 2 each, as many)");
    if (!(options.min_scale > 0.0) || !(options.max_scale >= options.min_scale) ||
        !std::isfinite(options.max_scale))
        throw InvalidInput(
            "the scale range must satisfy 0 < min_scale <= max_scale "
            "(finite)");
    const Eigen::Index n = rest.rows();
    Eigen::MatrixXd p(n, screen ? 2 : 3), q(n, screen ? 2 : 3);
    for (Eigen::Index i = 0; i < n; ++i)
    {
        p.row(i) = screen ? Eigen::RowVectorXd(screen->project(rest.row(i).transpose()).transpose())
                          : Eigen::RowVectorXd(rest.row(i));
        q.row(i) = screen
                       ? Eigen::RowVectorXd(screen->project(targets.row(i).transpose()).transpose())
                       : Eigen::RowVectorXd(targets.row(i));
    }
    const Eigen::MatrixXd tp = tangents(p), tq = tangents(q);
    const double scale_p = std::max(arc_lengths(p).back(), arc_lengths(q).back());
    std::vector<HandleTransform> out(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i)
    {
        HandleTransform& t = out[i];
        const bool directed =
            tp.row(i).norm() > kNullTangent * scale_p && tq.row(i).norm() > kNullTangent * scale_p;
        if (directed && screen)
        {
            const Eigen::Vector2d a = tp.row(i).transpose(), b = tq.row(i).transpose();
            const double angle = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
            t.rotation = Eigen::AngleAxisd(angle, screen->towards);
        }
        else if (directed)
            t.rotation = Eigen::AngleAxisd(Eigen::Quaterniond::FromTwoVectors(
                Vec3(tp.row(i).transpose()), Vec3(tq.row(i).transpose())));
        double sigma = 1.0;
        if (options.scaling != CurveScaling::Off)
        {
            const double lp = length_about(p, i);
            if (lp > 0.0)
                sigma = length_about(q, i) / lp;
            if (options.scaling == CurveScaling::Clamped)
                sigma = std::clamp(sigma, options.min_scale, options.max_scale);
            // A segment collapsed onto a point would flatten its vertex's neighbourhood.
            if (!(sigma > 0.0))
                sigma = 1.0;
        }
        t.stretch = sigma * Mat3::Identity();
    }
    return out;
}

std::vector<Mat3> propagate_curve_transforms(const CurveField& field,
                                             const std::vector<std::vector<HandleTransform>>& local,
                                             Interpolation interpolation)
{
    const std::size_t n = field.curve.size();
    std::vector<std::vector<LinearBlend>> blends(local.size());
    for (std::size_t c = 0; c < local.size(); ++c)
        for (const HandleTransform& t : local[c])
            blends[c].emplace_back(t, interpolation);
    std::vector<Mat3> out(n, Mat3::Identity());
    for (std::size_t i = 0; i < n; ++i)
    {
        const int c = field.curve[i];
        if (c < 0 || field.fixed[i])
            continue;
        if (static_cast<std::size_t>(c) >= blends.size() ||
            static_cast<std::size_t>(field.position[i]) >= blends[c].size())
            throw InvalidInput("no local transform for position " +
                               std::to_string(field.position[i]) + " of curve " +
                               std::to_string(c));
        out[i] = blends[c][field.position[i]](field.strength.strength[i]);
    }
    return out;
}

}  // namespace lapdeform
