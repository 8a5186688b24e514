#include <lapdeform/view/model.h>

#include <lapdeform/options/option_table.h>
#include <lapdeform/outputs.h>
#include <lapdeform/timing.h>

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>
#include <lapdeform/strength_field.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <utility>

namespace lapdeform::view {

using options::format_exact;
using options::option_flags;

std::string Session::command_line(const std::string& output) const
{
    std::ostringstream c;
    c << "lapdeform deform " << input << " -o " << output;
    for (const auto& h : handle)
        c << " --handle " << h;
    for (const auto& f : fixed)
        c << " --fixed " << f;
    const auto triple = [](const Vec3& v) {
        return format_exact(v.x()) + ',' + format_exact(v.y()) + ',' + format_exact(v.z());
    };
    if (degrees != 0.0)
        c << " --rotate " << triple(axis) << ':' << format_exact(degrees);
    if (pivot != "origin")
        c << " --pivot " << pivot;
    if (!translation.isZero())
        c << " --translate " << triple(translation);
    c << ' ' << option_flags(options);
    return c.str();
}

namespace {

// `output` with its stem followed by `suffix` ("out/pose.obj", "_target.txt": "out/pose_target.txt").
std::string beside(const std::string& output, const char* suffix)
{
    std::filesystem::path p(output);
    p.replace_filename(p.stem().string() + suffix);
    return p.string();
}

}  // namespace

std::string curve_target_path(const std::string& output)
{
    return beside(output, "_target.txt");
}

std::string curve_ids_path(const std::string& output)
{
    return beside(output, "_curve.txt");
}

std::string Model::command_line(const std::string& output) const
{
    if (curve_.empty())
        return session_.command_line(output);
    std::ostringstream c;
    c << "lapdeform curve " << session_.input << " -o " << output << " --curve sequence:"
      << curve_ids_path(output) << " --target " << curve_target_path(output) << " --match vertices --view "
      << format_exact(curve_view_.azimuth) << ',' << format_exact(curve_view_.elevation);
    for (const auto& f : session_.fixed)
        c << " --fixed " << f;
    c << ' ' << option_flags(session_.options);
    return c.str();
}

Model::Model(MeshFile file, Session session) : file_(std::move(file)), session_(std::move(session))
{
    faces_ = triangles(file_.mesh);
    rest_ = positions(file_.mesh);
    current_ = rest_;
    rebuild(session_);
}

Model::Model(MeshFile file, Session session, VertexIndices handle, VertexIndices fixed,
             ProgressSink* progress)
    : file_(std::move(file)), session_(std::move(session)), progress_(progress)
{
    faces_ = triangles(file_.mesh);
    rest_ = positions(file_.mesh);
    current_ = rest_;
    attempt([&] { build(session_, {std::move(handle), std::move(fixed)}); });
}

void Model::set_rotation(const Vec3& axis, double degrees)
{
    session_.axis = axis;
    session_.degrees = degrees;
    pose_handle();
}

void Model::turn(double degrees) { set_rotation(session_.axis, session_.degrees + degrees); }

void Model::set_translation(const Vec3& translation)
{
    session_.translation = translation;
    pose_handle();
}

void Model::set_pivot(const std::string& pivot)
{
    options::parse_pivot("pivot", pivot);
    session_.pivot = pivot;
    pose_handle();
}

void Model::set_handle(const std::vector<std::string>& handle)
{
    Session candidate = session_;
    candidate.handle = handle;
    if (curve_.empty())
    {
        constrain(candidate);
        return;
    }
    // Leaves curve mode unless the handle is refused.
    VertexIndices curve = std::move(curve_);
    curve_.clear();
    if (handle_stale_ == Stale::Options)
        rebuild(candidate);
    else
        constrain(candidate);
    if (!ok_)
    {
        curve_ = std::move(curve);
        return;
    }
    handle_stale_ = Stale::None;
    targets_.resize(0, 2);
    curve_error_[0] = curve_error_[1] = 0.0;
}

void Model::set_fixed(const std::vector<std::string>& fixed)
{
    Session candidate = session_;
    candidate.fixed = fixed;
    if (curve_.empty())
    {
        constrain(candidate);
        return;
    }
    set_curve(curve_, candidate, curve_view_, false);
    if (!ok_)
        return;
    if (handle_stale_ == Stale::None)  // the handle session takes the new set when curve mode ends
        handle_stale_ = Stale::Constraints;
    pose_curve();
}

void Model::set_options(const DeformationOptions& options)
{
    Session candidate = session_;
    candidate.options = options;
    if (curve_.empty())
    {
        rebuild(candidate);
        if (ok_)
            curve_session_.reset();  // the next stroke builds one of these options
        return;
    }
    set_curve(curve_, candidate, curve_view_, true);
    if (!ok_)
        return;
    handle_stale_ = Stale::Options;
    pose_curve();
}

void Model::pick_curve(const Polyline& stroke)
{
    try
    {
        const ScreenPlane plane = ScreenPlane::from_view(session_.view.azimuth, session_.view.elevation);
        VertexIndices curve = curve_from_stroke(file_.mesh, plane, stroke, session_.stroke);
        set_curve(std::move(curve), session_, session_.view, !curve_session_);
    }
    catch (const Error& e)
    {
        ok_ = false;
        error_ = e.what();
        return;
    }
    if (ok_)
        pose_curve();
}

void Model::set_stroke(const StrokeOptions& stroke)
{
    session_.stroke = stroke;
    ok_ = true;
}

void Model::set_curve_target(int i, const Eigen::Vector2d& target)
{
    if (curve_.empty())
        throw InvalidInput("curve-target: no curve (draw a stroke first)");
    if (i < 0 || i >= static_cast<int>(curve_.size()))
        throw InvalidInput("curve-target " + std::to_string(i) + ": the curve's points are 0 to " +
                           std::to_string(curve_.size() - 1));
    if (!target.allFinite())
        throw InvalidInput("curve-target: the point is not finite");
    const Polyline before = targets_;
    const Eigen::RowVector2d moved = target.transpose() - targets_.row(i);
    const double reach = session_.reach * along_.back();
    for (Eigen::Index j = 0; j < targets_.rows(); ++j)
    {
        const double t =
            reach > 0.0 ? std::abs(along_[j] - along_[i]) / reach : (j == i ? 0.0 : 1.0);
        targets_.row(j) += falloff(Falloff{}, t) * moved;
    }
    targets_.row(i) = target.transpose();  // exactly where it was dragged
    pose_curve();
    if (!ok_)
        targets_ = before;
}

void Model::set_reach(double reach)
{
    if (!(reach >= 0.0 && reach <= 1.0))
        throw InvalidInput("curve-reach: expected a share of the curve's length in [0, 1]");
    session_.reach = reach;
    ok_ = true;
}

void Model::set_curve_shape(const Polyline& shape)
{
    if (curve_.empty())
        throw InvalidInput("curve-shape: no curve (draw a stroke first)");
    const ScreenPlane plane = ScreenPlane::from_view(curve_view_.azimuth, curve_view_.elevation);
    Positions rest(static_cast<Eigen::Index>(curve_.size()), 3);
    for (std::size_t k = 0; k < curve_.size(); ++k)
        rest.row(static_cast<Eigen::Index>(k)) = rest_.row(curve_[k]);
    Polyline targets(rest.rows(), 2);
    try
    {
        if (shape.cols() != 2)
            throw InvalidInput("curve-shape: expected points of 2 coordinates in the curve's view");
        const Positions q = lapdeform::curve_targets(rest, shape, plane);
        for (Eigen::Index k = 0; k < q.rows(); ++k)
            targets.row(k) = plane.project(q.row(k).transpose()).transpose();
    }
    catch (const Error& e)
    {
        ok_ = false;
        error_ = e.what();
        return;
    }
    const Polyline before = targets_;
    targets_ = targets;
    pose_curve();
    if (!ok_)
        targets_ = before;
}

void Model::clear_curve()
{
    if (curve_.empty())
        return;
    curve_.clear();
    targets_.resize(0, 2);
    curve_error_[0] = curve_error_[1] = 0.0;
    const Stale stale = std::exchange(handle_stale_, Stale::None);
    if (stale == Stale::None)
    {
        pose();
        return;
    }
    if (stale == Stale::Options)
        rebuild(session_);
    else
        constrain(session_);
    if (!ok_)
        handle_stale_ = stale;
}

int Model::curve_factorizations() const
{
    return curve_session_ ? curve_session_->statistics().factorizations : 0;
}

void Model::set_curve(VertexIndices curve, const Session& candidate, const View& view, bool fresh)
{
    const VertexIndices rest_fixed =
        curve_session_ && !curve_.empty() ? curve_session_->deformer().fixed() : VertexIndices{};
    try
    {
        // A fixed selection that reaches the curve yields it (`CurveDeformer::set_curves`).
        const VertexIndices fixed = select_union(candidate.fixed, file_.mesh, file_.groups);
        const ScreenPlane plane = ScreenPlane::from_view(view.azimuth, view.elevation);
        const auto start = Clock::now();
        std::unique_ptr<CurveDeformer> session;
        if (fresh)
        {
            CurveOptions options;
            options.deformation = candidate.options;
            session = std::make_unique<CurveDeformer>(file_.mesh, options);
            ++sessions_built_;
        }
        CurveDeformer& target = fresh ? *session : *curve_session_;
        try
        {
            target.set_curves({curve}, fixed);
        }
        catch (const Error&)
        {
            // A failed factorisation leaves the session without curves: restore the one shown.
            if (!fresh && !curve_.empty())
                target.set_curves({curve_}, rest_fixed);
            throw;
        }
        target.set_view(plane);
        setup_ms_ = milliseconds_since(start);
        if (fresh)
            curve_session_ = std::move(session);
        Polyline targets(static_cast<Eigen::Index>(curve.size()), 2);
        for (std::size_t k = 0; k < curve.size(); ++k)
            targets.row(static_cast<Eigen::Index>(k)) =
                plane.project(rest_.row(curve[k]).transpose()).transpose();
        if (curve != curve_ ||
            !(view.azimuth == curve_view_.azimuth && view.elevation == curve_view_.elevation))
            targets_ = targets;
        along_ = arc_lengths(targets);
        curve_ = std::move(curve);
        curve_view_ = view;
        session_ = candidate;
        factorised_ = "curve of " + std::to_string(curve_.size()) + " vertices factorised in " +
                      format_ms(setup_ms_);
        ok_ = true;
    }
    catch (const Error& e)
    {
        ok_ = false;
        error_ = e.what();
    }
}

void Model::pose_curve()
{
    ++revision_;
    ok_ = true;
    try
    {
        const auto start = Clock::now();
        const CurvePose pose = curve_session_->pose_points({targets_});
        solve_ms_ = milliseconds_since(start);
        current_ = pose.positions;
        statistics_ = pose.statistics;
        curve_error_[0] = pose.max_error;
        curve_error_[1] = pose.rms_error;
    }
    catch (const Error& e)
    {
        ok_ = false;
        error_ = e.what();
    }
}

void Model::set_refinement(int iterations, double tolerance)
{
    if (iterations < 0 || iterations > kMaxRefinements || !(tolerance >= 0.0) || !std::isfinite(tolerance))
        throw InvalidInput("refine: expected N in [0, " + std::to_string(kMaxRefinements) +
                           "] iterations and a finite tolerance ≥ 0");
    // Neither session refactors: the refinement only changes how a pose is solved.
    session_.options.rotation_iterations = iterations;
    session_.options.rotation_tolerance = tolerance;
    if (deformer_)
        deformer_->set_refinement(iterations, tolerance);
    if (curve_session_)
        curve_session_->set_refinement(iterations, tolerance);
    pose();
}

void Model::set_show_field(bool show)
{
    session_.show_field = show;
    ++revision_;
    ok_ = true;
}

void Model::set_view(const View& view)
{
    session_.view = view;
    ++revision_;
    ok_ = true;
}

void Model::orbit(double azimuth_degrees, double elevation_degrees)
{
    session_.view.azimuth += azimuth_degrees;
    session_.view.elevation = std::clamp(session_.view.elevation + elevation_degrees, -89.0, 89.0);
    ++revision_;
    ok_ = true;
}

Panel Model::panel() const
{
    if (!curve_.empty())
    {
        Panel p{current_, faces_, {}, curve_, {}};
        if (session_.show_field)
            p.scalar = curve_session_->deformer().strength().strength;
        return p;
    }
    Panel p{current_, faces_, {}, handle_, {}};
    if (session_.show_field && deformer_ && !handle_.empty())
        p.scalar = deformer_->strength().strength;
    return p;
}

void Model::save(const std::string& path) const
{
    Outputs outputs(session_.input);
    outputs.add(path, "save", true);
    const std::string targets = curve_target_path(path), ids = curve_ids_path(path);
    if (!curve_.empty())
    {
        outputs.add(targets, "save", false);
        outputs.add(ids, "save", false);
    }
    Mesh result = file_.mesh;
    set_positions(result, current_);
    outputs.write(path, [&](const auto& to) { write_mesh(to, result, file_); });
    if (!curve_.empty())
    {
        outputs.write_stream(targets, [&](std::ostream& out) {
            for (Eigen::Index k = 0; k < targets_.rows(); ++k)
                out << format_exact(targets_(k, 0)) << ' ' << format_exact(targets_(k, 1)) << '\n';
        });
        outputs.write_stream(ids, [&](std::ostream& out) {
            for (int v : curve_)
                out << v << '\n';
        });
    }
    outputs.commit();
}

Model::Sets Model::select(const Session& candidate) const
{
    return {select_union(candidate.handle, file_.mesh, file_.groups),
            select_union(candidate.fixed, file_.mesh, file_.groups)};
}

void Model::attempt(const std::function<void()>& action)
{
    try
    {
        action();
    }
    catch (const Error& e)
    {
        ok_ = false;
        error_ = e.what();
        return;
    }
    pose();
}

void Model::constrain(const Session& candidate)
{
    attempt([&] {
        Sets sets = select(candidate);
        if (!deformer_ || sets.handle.empty())  // a session cannot drop its constraints: a new one
        {
            build(candidate, std::move(sets));
            return;
        }
        const VertexIndices rest_fixed = deformer_->fixed();
        const auto start = Clock::now();
        try
        {
            deformer_->set_constraints(sets.handle, sets.fixed);
        }
        catch (const Error&)
        {
            // A failed factorisation leaves the session unconstrained: restore the sets shown.
            if (!handle_.empty())
                deformer_->set_constraints(handle_, rest_fixed);
            throw;
        }
        setup_ms_ = milliseconds_since(start);
        handle_ = std::move(sets.handle);
        session_ = candidate;
        factorised_ = "factorised in " + format_ms(setup_ms_);
    });
}

void Model::rebuild(const Session& candidate)
{
    attempt([&] { build(candidate, select(candidate)); });
}

void Model::build(const Session& candidate, Sets sets)
{
    const auto start = Clock::now();
    auto deformer = std::make_unique<Deformer>(file_.mesh, candidate.options, progress_);
    ++sessions_built_;
    if (!sets.handle.empty())
        deformer->set_constraints(sets.handle, sets.fixed);
    setup_ms_ = milliseconds_since(start);
    deformer_ = std::move(deformer);
    handle_ = std::move(sets.handle);
    session_ = candidate;
    factorised_ = "factorised in " + format_ms(setup_ms_);
}

void Model::pose_handle()
{
    // In curve mode the handle's transform waits for curve mode to end: the curve's pose does
    // not depend on it.
    if (curve_.empty())
        pose();
}

void Model::pose()
{
    if (!curve_.empty())
    {
        pose_curve();
        return;
    }
    ++revision_;
    ok_ = true;
    if (handle_.empty() || !deformer_)
    {
        current_ = rest_;
        return;
    }
    try
    {
        const auto start = Clock::now();
        current_ = deformer_->deform(transform(), &statistics_);
        solve_ms_ = milliseconds_since(start);
    }
    catch (const Error& e)
    {
        ok_ = false;
        error_ = e.what();
    }
}

HandleTransform Model::transform() const
{
    const Vec3 pivot = options::parse_pivot("pivot", session_.pivot).at(rest_, handle_);
    const Vec3 axis = session_.axis.norm() > 0.0 ? session_.axis : Vec3(Vec3::UnitX());
    return HandleTransform::rotation_about(axis, session_.degrees, pivot, session_.translation);
}

}  // namespace lapdeform::view
