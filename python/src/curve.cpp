// Curve-driven editing on numpy arrays (lapdeform/curve.h): control curves from ids, waypoints
// or a stroke, their targets, and `CurveDeformer`, which poses frames on one factorisation.
// The curve command's own options keep the driver's names (`view`, `scale`, `stroke_radius`,
// `stroke_pick`) and spellings; the deformation options are the option table's keywords.

#include "convert.h"

#include <lapdeform/arrays.h>
#include <lapdeform/curve.h>
#include <lapdeform/errors.h>
#include <lapdeform/options/names.h>
#include <lapdeform/options/option_table.h>

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <pybind11/stl.h>
#include <string>
#include <vector>

namespace lapdeform::python
{

namespace
{

bool is_real(const py::array& a)
{
    const char kind = a.dtype().kind();
    return kind == 'f' || kind == 'i' || kind == 'u';
}

// Any real array of shape (k, 2) or (k, 3) as a polyline; its values are the library's to check
// (at least 2 points, finite), so that its messages say what is wrong.
Polyline to_polyline(const py::handle& object, const std::string& name)
{
    const py::array raw = py::array::ensure(object);
    if (!raw || !is_real(raw))
        refuse(name + ": expected an array of real numbers");
    if (raw.ndim() != 2 || (raw.shape(1) != 2 && raw.shape(1) != 3))
        refuse(name + ": expected shape (k, 2) or (k, 3), got " + shape_of(raw));
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    return Eigen::Map<const RowMajor>(a.data(), a.shape(0), a.shape(1));
}

py::array_t<double> polyline_numpy(const Polyline& p)
{
    py::array_t<double> out(
        {static_cast<py::ssize_t>(p.rows()), static_cast<py::ssize_t>(p.cols())});
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Map<RowMajor>(out.mutable_data(), p.rows(), p.cols()) = p;
    return out;
}

// Vertex ids in the order given (a curve's order matters, so they are neither sorted nor made
// unique); the library checks them against the mesh.
VertexIndices to_ordered_ids(const py::handle& object, const std::string& name)
{
    const py::array raw = py::array::ensure(object);
    if (!raw || raw.ndim() != 1 ||
        (raw.shape(0) > 0 && !(raw.dtype().kind() == 'i' || raw.dtype().kind() == 'u')))
        refuse(name + ": expected a 1-D array of integer vertex ids, in the curve's order");
    const auto integers = py::array_t<long long, py::array::forcecast>::ensure(raw);
    const auto ids = integers.unchecked<1>();
    VertexIndices v;
    for (py::ssize_t i = 0; i < raw.shape(0); ++i)
    {
        if (ids(i) < std::numeric_limits<int>::min() || ids(i) > std::numeric_limits<int>::max())
            refuse(name + ": id " + std::to_string(ids(i)) + " is outside the vertices");
        v.push_back(static_cast<int>(ids(i)));
    }
    return v;
}

// A list of curves, each a 1-D integer array.
std::vector<VertexIndices> to_curves(const py::handle& object)
{
    // One curve's ids alone would read as curves of one vertex each: say what was meant.
    const bool one_curve =
        py::isinstance<py::array>(object) && object.cast<py::array>().ndim() == 1;
    if (!py::isinstance<py::sequence>(object) || py::isinstance<py::str>(object) || one_curve)
        refuse("curves: expected a list of curves, each an array of vertex ids ([ids] for one "
               "curve)");
    std::vector<VertexIndices> curves;
    const auto list = object.cast<py::sequence>();
    for (std::size_t c = 0; c < list.size(); ++c)
        curves.push_back(to_ordered_ids(list[c], "curves[" + std::to_string(c) + "]"));
    return curves;
}

// One polyline per curve.
std::vector<Polyline> to_polylines(const py::handle& object, const std::string& name)
{
    // One curve's polyline alone would read as polylines of one point each.
    const bool one_curve =
        py::isinstance<py::array>(object) && object.cast<py::array>().ndim() == 2;
    if (!py::isinstance<py::sequence>(object) || py::isinstance<py::str>(object) || one_curve)
        refuse(name + ": expected a list of polylines, one (k, 2) or (k, 3) array per curve "
                      "([target] for one curve)");
    std::vector<Polyline> polylines;
    const auto list = object.cast<py::sequence>();
    for (std::size_t c = 0; c < list.size(); ++c)
        polylines.push_back(to_polyline(list[c], name + "[" + std::to_string(c) + "]"));
    return polylines;
}

// None (front), the driver's `front`, `side`, `top` or "AZ,EL", or (azimuth, elevation) in degrees.
ScreenPlane to_view(const py::handle& object)
{
    try
    {
        if (object.is_none())
            return {};
        if (py::isinstance<py::str>(object))
            return parse_screen_plane(object.cast<std::string>());
        const auto angles = object.cast<std::vector<double>>();
        if (angles.size() != 2)
            refuse("expected (azimuth, elevation) in degrees");
        return ScreenPlane::from_view(angles[0], angles[1]);
    }
    catch (const py::cast_error&)
    {
        refuse("view: expected front, side, top, \"AZ,EL\" or (azimuth, elevation)");
    }
    catch (const InvalidInput& e)
    {
        refuse(std::string("view: ") + e.what());
    }
}

CurveOptions to_curve_options(const py::handle& view, const std::string& scale,
                              const std::optional<std::string>& preset, const py::kwargs& keywords)
{
    CurveOptions o;
    o.deformation = to_options(preset, keywords);
    o.transforms = options::parse_curve_scale("scale", scale);
    o.view = to_view(view);
    return o;
}

Mesh to_mesh(const py::handle& V, const py::handle& F)
{
    return mesh_from_arrays(to_positions(V, "V"), to_faces(F));
}

py::list curves_numpy(const std::vector<VertexIndices>& curves)
{
    py::list list;
    for (const VertexIndices& c : curves)
        list.append(to_numpy(c));
    return list;
}

// A pose as Python sees it: V2, or with `full` the `CurvePose`.
py::object pose_result(CurvePose&& pose, bool full)
{
    if (full)
        return py::cast(std::move(pose));
    return to_numpy(pose.positions);
}

// The library's session on arrays: the mesh and options given once, curves set (and the
// system factored) in the constructor and by `set_curves`.
class PyCurveDeformer
{
  public:
    PyCurveDeformer(const py::handle& V, const py::handle& F, const py::handle& curves,
                    const py::handle& fixed, const py::handle& view, const std::string& scale,
                    const std::optional<std::string>& preset, const py::kwargs& keywords)
    {
        const Mesh mesh = to_mesh(V, F);
        const CurveOptions o = to_curve_options(view, scale, preset, keywords);
        {
            py::gil_scoped_release release;
            session_ = std::make_unique<CurveDeformer>(mesh, o);
        }
        set_curves(curves, fixed);
    }

    void set_curves(const py::handle& curves, const py::handle& fixed)
    {
        const std::vector<VertexIndices> c = to_curves(curves);
        const VertexIndices f = to_indices(fixed, "fixed", session_->deformer().mesh());
        py::gil_scoped_release release;
        session_->set_curves(c, f);
    }

    py::object pose(const py::handle& targets, bool full) const
    {
        return posed(&CurveDeformer::pose, targets, "targets", full);
    }

    py::object pose_points(const py::handle& points, bool full) const
    {
        return posed(&CurveDeformer::pose_points, points, "points", full);
    }

    py::list retarget(const py::handle& frames, const std::string& match, bool full) const
    {
        const std::optional<CurveMatch> matched = from_string<CurveMatch>(match);
        if (!matched)
            refuse("match " + quote(match) + ": expected " + names_of<CurveMatch>());
        if (!py::isinstance<py::sequence>(frames) || py::isinstance<py::str>(frames))
            refuse("frames: expected a list of frames, each a list of polylines (one per curve)");
        std::vector<std::vector<Polyline>> f;
        const auto list = frames.cast<py::sequence>();
        for (std::size_t k = 0; k < list.size(); ++k)
            f.push_back(to_polylines(list[k], "frames[" + std::to_string(k) + "]"));
        std::vector<CurvePose> poses;
        try
        {
            py::gil_scoped_release release;
            session_->retarget(
                f, [&poses](std::size_t, const CurvePose& p) { poses.push_back(p); }, *matched);
        }
        catch (const InvalidInput& e)
        {
            refuse("frames[" + std::to_string(poses.size()) + "]: " + e.what());
        }
        py::list out;
        for (CurvePose& p : poses)
            out.append(pose_result(std::move(p), full));
        return out;
    }

    void set_view(const py::handle& view) { session_->set_view(to_view(view)); }

    void set_refinement(int iterations, double tolerance)
    {
        session_->set_refinement(iterations, tolerance);
    }

    py::list curves() const { return curves_numpy(session_->curves()); }
    py::array_t<int> fixed() const { return to_numpy(session_->deformer().fixed()); }
    py::array_t<double> strength() const { return to_numpy(session_->field().strength.strength); }
    long long unknowns() const { return static_cast<long long>(session_->deformer().unknowns()); }
    int factorizations() const { return session_->statistics().factorizations; }
    int poses() const { return session_->statistics().poses; }

  private:
    // `solve` (pose or pose_points) on the targets `given` (named `name` in refusals), with the
    // GIL released while it runs.
    py::object posed(CurvePose (CurveDeformer::*solve)(const std::vector<Polyline>&) const,
                     const py::handle& given, const char* name, bool full) const
    {
        const std::vector<Polyline> targets = to_polylines(given, name);
        CurvePose p;
        {
            py::gil_scoped_release release;
            p = (session_.get()->*solve)(targets);
        }
        return pose_result(std::move(p), full);
    }

    std::unique_ptr<CurveDeformer> session_;
};

} // namespace

void add_curve_bindings(py::module_& m)
{
    py::class_<CurvePose>(m, "CurvePose",
                          "One posed frame of a CurveDeformer (pose, pose_points or retarget "
                          "with full=True).")
        .def_property_readonly(
            "positions", [](const CurvePose& p) { return to_numpy(p.positions); },
            "The deformed V (#V, 3).")
        .def_property_readonly(
            "targets", [](const CurvePose& p) { return to_numpy(p.targets); },
            "The curve vertices' targets (n, 3), the curves concatenated in order.")
        .def_readonly("max_error", &CurvePose::max_error,
                      "The largest distance of a curve vertex from its target, mesh units.")
        .def_readonly("rms_error", &CurvePose::rms_error,
                      "The root mean square of the curve vertices' distances from their targets.")
        .def_property_readonly(
            "iterations", [](const CurvePose& p) { return p.statistics.iterations; },
            "Rotation-refinement iterations run (rotation_iterations, or fewer once converged).")
        .def_property_readonly(
            "volume_solves", [](const CurvePose& p) { return p.statistics.volume_solves; },
            "Back-substitutions of preserve_volume (0 without it).");

    m.def(
        "read_polyline",
        [](const std::string& path)
        { return polyline_numpy(read_polyline(std::filesystem::path(path))); },
        py::arg("path"),
        "Reads a polyline (a target or a stroke) as the driver's curve command does: one point a "
        "line, 2 or 3 numbers, '#' comments. Returns (k, 2) or (k, 3) float64, k >= 2. Raises "
        "OSError naming the file when it cannot be opened, ValueError naming the line on a bad "
        "point.");

    m.def(
        "read_curve_ids",
        [](const std::string& path)
        { return to_numpy(read_curve_ids(std::filesystem::path(path))); },
        py::arg("path"),
        "Reads vertex ids in the order given (the driver's --curve ids:FILE; '#' comments), "
        "unchecked against a mesh (curve_from_ids checks them).");

    m.def(
        "curve_from_ids",
        [](const py::handle& V, const py::handle& F, const py::handle& ids,
           const std::string& adjacency)
        {
            const Mesh mesh = to_mesh(V, F);
            if (adjacency != "path" && adjacency != "sequence")
                refuse("adjacency " + quote(adjacency) + ": expected path|sequence");
            return to_numpy(curve_from_ids(mesh, to_ordered_ids(ids, "ids"),
                                           adjacency == "path" ? CurveAdjacency::Path
                                                               : CurveAdjacency::Sequence));
        },
        py::arg("V"), py::arg("F"), py::arg("ids"), py::kw_only(), py::arg("adjacency") = "path",
        "A control curve from ordered vertex ids, checked: at least 2, in range, none repeated, "
        "and with adjacency='path' (the default) consecutive ones sharing an edge; 'sequence' "
        "takes any order. Returns the ids (int32).");

    m.def(
        "curve_from_waypoints",
        [](const py::handle& V, const py::handle& F, const py::handle& waypoints)
        {
            const Mesh mesh = to_mesh(V, F);
            const VertexIndices w = to_ordered_ids(waypoints, "waypoints");
            VertexIndices curve;
            {
                py::gil_scoped_release release;
                curve = curve_from_waypoints(mesh, w);
            }
            return to_numpy(curve);
        },
        py::arg("V"), py::arg("F"), py::arg("waypoints"),
        "A control curve through the waypoints, consecutive ones joined by a shortest path over "
        "the mesh's edges (the driver's --curve path:I,J,K). Returns the path's vertex ids "
        "(int32), each waypoint once.");

    m.def(
        "curve_from_stroke",
        [](const py::handle& V, const py::handle& F, const py::handle& stroke,
           const py::handle& view, double stroke_radius, const std::string& stroke_pick)
        {
            const Mesh mesh = to_mesh(V, F);
            const Polyline s = to_polyline(stroke, "stroke");
            const ScreenPlane plane = to_view(view);
            const StrokeOptions o{stroke_radius,
                                  options::parse_enum<StrokePick>("stroke_pick", stroke_pick)};
            VertexIndices curve;
            {
                py::gil_scoped_release release;
                curve = curve_from_stroke(mesh, plane, s, o);
            }
            return to_numpy(curve);
        },
        py::arg("V"), py::arg("F"), py::arg("stroke"), py::kw_only(), py::arg("view") = py::none(),
        py::arg("stroke_radius") = 0.0, py::arg("stroke_pick") = "thin",
        "A control curve from a stroke (k, 2) drawn in view's screen plane (the driver's --curve "
        "stroke:FILE): the visible vertices near it, in the stroke's order. stroke_pick='thin' "
        "takes one vertex a step (the nearest to each stroke sample within stroke_radius, default "
        "the mean edge length), 'band' every visible vertex within stroke_radius (default half the "
        "mean edge). Returns the vertex ids (int32); raises ValueError when fewer than 2 are "
        "picked.");

    m.def(
        "visible_vertices",
        [](const py::handle& V, const py::handle& F, const py::handle& view)
        {
            const Mesh mesh = to_mesh(V, F);
            const ScreenPlane plane = to_view(view);
            std::vector<char> flags;
            {
                py::gil_scoped_release release;
                flags = visible_vertices(mesh, positions(mesh), plane);
            }
            py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
            std::copy(flags.begin(), flags.end(), out.mutable_data());
            return out;
        },
        py::arg("V"), py::arg("F"), py::kw_only(), py::arg("view") = py::none(),
        "Whether each vertex is visible in view (no triangle but its own between it and the "
        "orthographic camera): a boolean mask (#V,).");

    m.def(
        "arc_lengths",
        [](const py::handle& polyline)
        { return to_numpy(arc_lengths(to_polyline(polyline, "polyline"))); },
        py::arg("polyline"),
        "The cumulative arc lengths (k,) of a polyline (k, 2) or (k, 3), from 0.");

    m.def(
        "resample_by_arc_length",
        [](const py::handle& polyline, const std::vector<double>& s)
        { return polyline_numpy(resample_by_arc_length(to_polyline(polyline, "polyline"), s)); },
        py::arg("polyline"), py::arg("s"),
        "The points of the polyline at the arc lengths s (clamped to its length): (len(s), 2 or "
        "3).");

    m.def(
        "curve_targets",
        [](const py::handle& rest, const py::handle& target, const py::handle& view)
        {
            return to_numpy(curve_targets(to_positions(rest, "rest"), to_polyline(target, "target"),
                                          to_view(view)));
        },
        py::arg("rest"), py::arg("target"), py::kw_only(), py::arg("view") = py::none(),
        "Each curve vertex's target point (n, 3): the target polyline (k, 2 in view's plane, the "
        "depths the rest points'; or k, 3) resampled at the rest curve's (n, 3) arc-length "
        "fractions.");

    py::class_<PyCurveDeformer>(m, "CurveDeformer",
                                "A curve-editing session: the curves' vertices are the handle, "
                                "fixed stays at rest; the system is factored once per set of "
                                "curves and each pose (a target polyline per curve) is one solve, "
                                "so a retargeting costs one factorisation and a solve per frame.")
        .def(py::init<const py::handle&, const py::handle&, const py::handle&, const py::handle&,
                      const py::handle&, const std::string&, const std::optional<std::string>&,
                      const py::kwargs&>(),
             py::arg("V"), py::arg("F"), py::arg("curves"), py::kw_only(),
             py::arg("fixed") = py::none(), py::arg("view") = py::none(), py::arg("scale") = "on",
             py::arg("preset") = py::none(),
             "Sets up the mesh V (#V, 3), F (#F, 3) with the deformation options as keywords, "
             "and factors for curves (a list of vertex-id arrays, each in its curve's order, as "
             "curve_from_ids, curve_from_waypoints or curve_from_stroke give them) and fixed "
             "(indices, a mask or a selection string). view is the plane of 2D targets (front, "
             "side, top, \"AZ,EL\" or (azimuth, elevation); default front), scale the local "
             "transforms' scale (on, off or clamped:MIN,MAX), as the driver's curve command "
             "takes them.")
        .def("set_curves", &PyCurveDeformer::set_curves, py::arg("curves"),
             py::arg("fixed") = py::none(),
             "Sets new curves and fixed set, and factors again (counted in factorizations).")
        .def("pose", &PyCurveDeformer::pose, py::arg("targets"), py::kw_only(),
             py::arg("full") = false,
             "Solves for one target polyline per curve (each (k, 2) in the view's plane, the curve "
             "keeping its depth, or (k, 3)), matched to the curve by arc length. Returns V2 "
             "(#V, 3), or with full=True a CurvePose (positions, targets, max_error, rms_error).")
        .def("pose_points", &PyCurveDeformer::pose_points, py::arg("points"), py::kw_only(),
             py::arg("full") = false,
             "Solves with every curve vertex's own target, not resampled: one (n, 2) or (n, 3) "
             "array per curve, a row per curve vertex in the curve's order. Returns as pose.")
        .def("retarget", &PyCurveDeformer::retarget, py::arg("frames"), py::kw_only(),
             py::arg("match") = "arc-length", py::arg("full") = false,
             "Poses each frame (a list of target polylines, one per curve) in order on the one "
             "factorisation: a list of V2 (or of CurvePose with full=True), frame k as "
             "pose(frames[k]) gives it, or with match=\"vertices\" (one point per curve vertex) "
             "as pose_points(frames[k]) does.")
        .def("set_view", &PyCurveDeformer::set_view, py::arg("view"),
             "Makes view the plane of later 2D targets; the factorisation stays.")
        .def("set_refinement", &PyCurveDeformer::set_refinement, py::arg("iterations"),
             py::arg("tolerance"),
             "Sets the rotation refinement of later poses (rotation_iterations, "
             "rotation_tolerance); the factorisation stays.")
        .def_property_readonly("curves", &PyCurveDeformer::curves,
                               "The curves, a list of int32 arrays.")
        .def_property_readonly("fixed", &PyCurveDeformer::fixed,
                               "The fixed set without the vertices on a curve (those follow it).")
        .def_property_readonly("strength", &PyCurveDeformer::strength,
                               "The curves' strength field, (#V,).")
        .def_property_readonly("unknowns", &PyCurveDeformer::unknowns,
                               "The order of the factored system.")
        .def_property_readonly("factorizations", &PyCurveDeformer::factorizations,
                               "Successful set_curves calls, the constructor's included (each "
                               "factors once).")
        .def_property_readonly("poses", &PyCurveDeformer::poses,
                               "Successful poses (pose, pose_points, each frame of retarget).");

    m.def(
        "curve_deform",
        [](const py::handle& V, const py::handle& F, const py::handle& curves,
           const py::handle& targets, const py::handle& fixed, const py::handle& view,
           const std::string& scale, const std::optional<std::string>& preset, bool full,
           const py::kwargs& keywords)
        {
            const PyCurveDeformer session(V, F, curves, fixed, view, scale, preset, keywords);
            return session.pose(targets, full);
        },
        py::arg("V"), py::arg("F"), py::arg("curves"), py::arg("targets"), py::kw_only(),
        py::arg("fixed") = py::none(), py::arg("view") = py::none(), py::arg("scale") = "on",
        py::arg("preset") = py::none(), py::arg("full") = false,
        "One curve edit: CurveDeformer(V, F, curves, ...).pose(targets). Returns V2 (#V, 3), or a "
        "CurvePose with full=True.");
}

} // namespace lapdeform::python
