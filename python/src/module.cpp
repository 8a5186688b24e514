// The `lapdeform._lapdeform` extension: the library on numpy arrays. Options are the driver's,
// by the same table (options/): a keyword is an entry's key, its value the text the driver
// takes (numbers and booleans are spelled as the driver would spell them). The array conversions
// are convert.h's, the curve-editing bindings curve.cpp's.

#include "convert.h"

#include <lapdeform/batch.h>
#include <lapdeform/options/edit_table.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/report/run_records.h>

#include <lapdeform/arrays.h>
#include <lapdeform/benchmark.h>
#include <lapdeform/compare.h>
#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/metrics.h>
#include <lapdeform/strength_field.h>

#include <nlohmann/json.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace lapdeform::python {

namespace {

Vec3 to_vec3(const py::handle& object, const char* name)
{
    const auto v = object.cast<std::vector<double>>();
    if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        refuse(std::string(name) + ": expected three finite numbers");
    return {v[0], v[1], v[2]};
}

// A word of the edit table from its text, as a manifest or the driver reads it.
options::EditWords edit_word(const char* key, const std::string& text)
{
    return options::edit_words_from({{key, {text}}}, "", options::Naming::Key);
}

// rotate = ("x", 15), ((ax, ay, az), degrees) or "x:15"; pivot = "origin", "centroid", "X,Y,Z"
// or (x, y, z), over the rest positions P; translate = (dx, dy, dz) or "DX,DY,DZ".
HandleTransform to_transform(const py::handle& rotate, const py::handle& pivot,
                             const py::handle& translate, const Positions& P,
                             const VertexIndices& handle)
{
    options::Rotation r;
    if (py::isinstance<py::str>(rotate))
        r = edit_word("rotate", rotate.cast<std::string>()).rotate;
    else if (!rotate.is_none())
    {
        const auto pair = rotate.cast<py::tuple>();
        if (pair.size() != 2)
            refuse("rotate: expected (axis, degrees), e.g. (\"x\", 15) or ((0, 0, 1), 30)");
        if (py::isinstance<py::str>(pair[0]))
            r = edit_word("rotate", pair[0].cast<std::string>() + ":" + options::format_exact(pair[1].cast<double>()))
                    .rotate;
        else
        {
            r.axis = to_vec3(pair[0], "rotate");
            r.degrees = pair[1].cast<double>();
        }
    }
    const Vec3 c = py::isinstance<py::str>(pivot) ? edit_word("pivot", pivot.cast<std::string>()).pivot.at(P, handle)
                                                  : to_vec3(pivot, "pivot");
    const Vec3 t = translate.is_none()                ? Vec3::Zero()
                   : py::isinstance<py::str>(translate) ? edit_word("translate", translate.cast<std::string>()).translate
                                                        : to_vec3(translate, "translate");
    return HandleTransform::rotation_about(r.axis, r.degrees, c, t);
}

// The library's session on arrays.
class PyDeformer
{
  public:
    PyDeformer(const py::handle& V, const py::handle& F, const std::optional<std::string>& preset,
               const py::kwargs& keywords)
    {
        const Mesh mesh = mesh_from_arrays(to_positions(V, "V"), to_faces(F));
        const DeformationOptions o = to_options(preset, keywords);
        py::gil_scoped_release release;
        session_ = std::make_unique<Deformer>(mesh, o);
    }

    void set_constraints(const py::handle& handle, const py::handle& fixed, const py::handle& roi)
    {
        const Mesh& mesh = session_->mesh();
        const VertexIndices h = to_indices(handle, "handle", mesh);
        const VertexIndices f = to_indices(fixed, "fixed", mesh);
        const VertexIndices r = to_indices(roi, "roi", mesh);
        py::gil_scoped_release release;
        session_->set_constraints(h, f, r);
    }

    py::array_t<double> deform(const py::handle& rotate, const py::handle& pivot,
                               const py::handle& translate) const
    {
        const HandleTransform t =
            to_transform(rotate, pivot, translate, session_->rest_positions(), session_->handle());
        Positions x;
        {
            py::gil_scoped_release release;
            x = session_->deform(t);
        }
        return to_numpy(x);
    }

    py::array_t<double> deform_general(const py::handle& transforms, const py::handle& handle_targets,
                                       const py::handle& fixed_targets) const
    {
        const auto raw = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(transforms);
        const auto n = static_cast<py::ssize_t>(session_->mesh().n_vertices());
        if (!raw || raw.ndim() != 3 || raw.shape(0) != n || raw.shape(1) != 3 || raw.shape(2) != 3)
            refuse("transforms: expected shape (" + std::to_string(n) + ", 3, 3)" +
                   (raw ? ", got " + shape_of(raw) : std::string()));
        const auto view = raw.unchecked<3>();
        std::vector<Mat3> T(static_cast<std::size_t>(n));
        for (py::ssize_t i = 0; i < n; ++i)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    T[static_cast<std::size_t>(i)](r, c) = view(i, r, c);
        const Positions q = to_positions(handle_targets, "handle_targets");
        Positions f;
        if (fixed_targets.is_none())
        {
            f.resize(static_cast<Eigen::Index>(session_->fixed().size()), 3);
            for (std::size_t k = 0; k < session_->fixed().size(); ++k)
                f.row(static_cast<Eigen::Index>(k)) = session_->rest_positions().row(session_->fixed()[k]);
        }
        else
            f = to_positions(fixed_targets, "fixed_targets");
        Positions x;
        {
            py::gil_scoped_release release;
            x = session_->deform(T, q, f);
        }
        return to_numpy(x);
    }

    py::array_t<double> strength() const { return to_numpy(session_->strength().strength); }
    py::array_t<int> handle() const { return to_numpy(session_->handle()); }
    py::array_t<int> fixed() const { return to_numpy(session_->fixed()); }
    long long unknowns() const { return static_cast<long long>(session_->unknowns()); }

    py::dict measure(const py::handle& deformed, const py::handle& targets) const;

  private:
    std::unique_ptr<Deformer> session_;
};

// The metrics under the names of the driver's JSON records (`metric_columns`): counts as int,
// a metric that does not apply (the volume ratio of an open mesh) as None.
py::dict metrics_dict(const DeformationMetrics& m)
{
    py::dict d;
    for (const MetricColumn& c : metric_columns())
    {
        const double v = c.value(m);
        d[c.name] = std::isnan(v) ? py::object(py::none())
                    : c.count     ? py::object(py::int_(static_cast<long long>(v)))
                                  : py::object(py::float_(v));
    }
    return d;
}

py::dict PyDeformer::measure(const py::handle& deformed, const py::handle& targets) const
{
    return metrics_dict(measure_deformation(session_->mesh(), to_positions(deformed, "deformed"),
                                            session_->handle(), to_positions(targets, "targets")));
}

const char* kind_name(options::ValueKind kind)
{
    switch (kind)
    {
        case options::ValueKind::Switch: return "switch";
        case options::ValueKind::Choice: return "choice";
        case options::ValueKind::Falloff: return "falloff";
        case options::ValueKind::Real: return "real";
        case options::ValueKind::Integer: return "integer";
    }
    return "text";
}

py::list option_list()
{
    py::list list;
    for (const options::OptionSpec& s : options::option_table())
    {
        py::dict d;
        d["key"] = std::string(s.key);
        d["flag"] = std::string(s.flag);
        d["help"] = std::string(s.help);
        d["default"] = s.default_text();
        py::list choices;
        for (const auto& c : s.choices)
            choices.append(std::string(c.name));
        d["choices"] = choices;
        d["range"] = s.range_text();
        d["kind"] = kind_name(s.kind);
        list.append(d);
    }
    return list;
}

// Every option of `o` as the driver spells it, by key (the report's `options`, as text).
py::dict options_dict(const DeformationOptions& o)
{
    py::dict d;
    for (const options::OptionSpec& s : options::option_table())
        if (s.print)
            d[py::str(std::string(s.key))] = s.print(o);
    return d;
}

// `lapdeform::compare` on arrays: one edit, several schemes (each a dict of keywords), measured
// alike; a dict per scheme.
py::list compare_schemes(const py::handle& V, const py::handle& F, const py::handle& handle, const py::handle& fixed,
                         const py::handle& roi, const py::handle& rotate, const py::handle& pivot,
                         const py::handle& translate, const py::list& schemes, double agreement,
                         double weight_factor, int timed_poses)
{
    const Mesh mesh = mesh_from_arrays(to_positions(V, "V"), to_faces(F));
    ComparisonEdit edit;
    edit.handle = to_indices(handle, "handle", mesh);
    edit.fixed = to_indices(fixed, "fixed", mesh);
    edit.region = to_indices(roi, "roi", mesh);
    edit.transform = to_transform(rotate, pivot, translate, positions(mesh), edit.handle);
    std::vector<DeformationOptions> options;
    for (const py::handle& scheme : schemes)
    {
        if (!py::isinstance<py::dict>(scheme))
            refuse("schemes: expected a dict of options per scheme, e.g. {\"weights\": \"uniform\"}");
        std::map<std::string, std::string, std::less<>> given;
        for (const auto& [key, value] : scheme.cast<py::dict>())
            given[key.cast<std::string>()] = spelled(value);
        options.push_back(options::options_from(given, "", options::Naming::Key));
    }
    ComparisonOptions protocol;
    protocol.agreement = agreement;
    protocol.weight_factor = weight_factor;
    protocol.timed_poses = timed_poses;
    ComparisonTable table;
    {
        py::gil_scoped_release release;
        table = compare(mesh, edit, options, protocol);
    }
    py::list rows;
    for (const ComparisonRow& row : table.rows)
    {
        py::dict d;
        d["options"] = options_dict(row.options);
        d["metrics"] = metrics_dict(row.metrics);
        d["setup_ms"] = row.setup_ms;
        d["pose_ms"] = row.pose_ms;
        rows.append(d);
    }
    return rows;
}

// `lapdeform::benchmark` on arrays: the driver's JSON record of it (report::benchmark_json).
py::dict benchmark_edit(const py::handle& V, const py::handle& F, const py::handle& handle,
                        const py::handle& fixed, const py::handle& roi, const py::handle& rotate,
                        const py::handle& pivot, const py::handle& translate, int poses,
                        int repetitions, const std::optional<std::string>& preset,
                        const py::kwargs& keywords)
{
    BenchmarkOptions protocol;
    protocol.poses = poses;
    protocol.repetitions = repetitions;
    try
    {
        validate(protocol);
    }
    catch (const InvalidOption& e)
    {
        refuse(e.field() + ": " + e.reason());
    }
    const Mesh mesh = mesh_from_arrays(to_positions(V, "V"), to_faces(F));
    const DeformationOptions options = to_options(preset, keywords);
    ComparisonEdit edit;
    edit.handle = to_indices(handle, "handle", mesh);
    edit.fixed = to_indices(fixed, "fixed", mesh);
    edit.region = to_indices(roi, "roi", mesh);
    edit.transform = to_transform(rotate, pivot, translate, positions(mesh), edit.handle);
    BenchmarkResult b;
    {
        py::gil_scoped_release release;
        b = benchmark(mesh, edit, options, protocol);
    }
    report::BenchmarkRun run;
    run.handle_count = edit.handle.size();
    run.fixed_count = edit.fixed.size();
    run.options = options;
    run.protocol = protocol;
    nlohmann::json record = report::benchmark_json(mesh, run, b);
    // Arrays come from no file and no command line, so the driver's words for them are left out.
    record.erase("input");
    record.erase("arguments");
    record["timings_ms"].erase("load");
    py::dict result = py::module_::import("json").attr("loads")(record.dump());
    result["last_pose"] = to_numpy(b.last_pose);
    return result;
}

// A batch's plan for the client: the shard's groups, each a list of (index, line, text) of its
// edits (what a worker reads back with `batch::parse_edit`), and the refused edits' results.
py::dict batch_plan(const std::string& path, int shard_index, int shard_count)
{
    const batch::Shard shard =
        batch::parse_shard("shard", std::to_string(shard_index) + "/" + std::to_string(shard_count));
    const batch::Manifest manifest = batch::read_manifest(path);
    py::list groups;
    const auto grouped = batch::group_edits(manifest);
    for (std::size_t g = 0; g < grouped.size(); ++g)
    {
        if (!batch::in_shard(g, shard))
            continue;
        py::list items;
        for (std::size_t i : grouped[g])
        {
            const batch::EditRequest& r = manifest.edits[i];
            items.append(py::make_tuple(r.index, r.line, r.text));
        }
        groups.append(items);
    }
    py::list refused;
    if (shard.index == 0)
        for (const batch::EditRequest& r : manifest.edits)
            if (!r.error.empty())
                refused.append(py::make_tuple(r.index, batch::to_json(batch::refused(r)).dump()));
    py::dict plan;
    plan["folder"] = manifest.folder.string();
    plan["edits"] = manifest.edits.size();
    plan["groups"] = groups;
    plan["refused"] = refused;
    return plan;
}

// One group of a plan, run by the same code as the driver's `batch`: (index, result as JSON).
py::list batch_run_group(const std::string& folder,
                         const std::vector<std::tuple<std::size_t, std::size_t, std::string>>& items)
{
    std::vector<batch::EditRequest> requests;
    for (const auto& [index, line, text] : items)
    {
        requests.push_back(batch::parse_edit(text, line, folder));
        requests.back().index = index;
    }
    for (const batch::EditRequest& r : requests)
        if (!r.error.empty() || r.group_key != requests.front().group_key)
            throw InvalidInput("line " + std::to_string(r.line) + ": not an edit of this group");
    std::vector<batch::EditResult> results;
    {
        py::gil_scoped_release release;
        results = batch::run_group(requests);
    }
    py::list out;
    for (const batch::EditResult& r : results)
        out.append(py::make_tuple(r.index, batch::to_json(r).dump()));
    return out;
}

}  // namespace

}  // namespace lapdeform::python

PYBIND11_MODULE(_lapdeform, m)
{
    using namespace lapdeform;
    using namespace lapdeform::python;
    m.doc() = "Large mesh deformation with Laplacian coordinates, on numpy arrays.";

    py::register_exception_translator([](std::exception_ptr p) {
        try
        {
            if (p)
                std::rethrow_exception(p);
        }
        catch (const InvalidInput& e)
        {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
        catch (const IoError& e)
        {
            PyErr_SetString(PyExc_OSError, e.what());
        }
        catch (const TooLargeError& e)
        {
            PyErr_SetString(PyExc_MemoryError, options::too_large_message(e, options::Naming::Key).c_str());
        }
        catch (const SolverError& e)
        {
            PyErr_SetString(PyExc_ArithmeticError, e.what());
        }
    });

    m.def(
        "read_mesh",
        [](const std::string& path) {
            const MeshFile file = read_mesh(path);
            py::dict groups;
            for (const auto& name : file.groups.names)
                groups[py::str(name)] = to_numpy(file.groups.vertices(file.mesh, name));
            return py::make_tuple(to_numpy(positions(file.mesh)), faces_numpy(file.mesh), groups);
        },
        py::arg("path"),
        "Reads a triangle mesh (.obj, .off, .ply, .stl) with exact coordinates.\n\n"
        "Returns (V, F, groups): V float64 (#V, 3), F int32 (#F, 3), groups a dict from each OBJ "
        "group's name to its sorted vertex indices. Raises OSError naming the file when it "
        "cannot be read.");

    m.def(
        "write_mesh",
        [](const std::string& path, const py::handle& V, const py::handle& F) {
            const Mesh mesh = mesh_from_arrays(to_positions(V, "V"), to_faces(F));
            py::gil_scoped_release release;
            write_mesh(path, mesh);
        },
        py::arg("path"), py::arg("V"), py::arg("F"),
        "Writes V (#V, 3) and F (#F, 3) by the extension of path (.obj, .off, .ply, .stl), "
        "coordinates exactly; the file is written to a temporary file and renamed, so a failed "
        "write never leaves a partial file. Raises OSError naming the file.");

    m.def(
        "deform",
        [](const py::handle& V, const py::handle& F, const py::handle& handle, const py::handle& fixed,
           const py::handle& roi, const py::handle& rotate, const py::handle& pivot,
           const py::handle& translate, const std::optional<std::string>& preset,
           const py::kwargs& keywords) {
            PyDeformer session(V, F, preset, keywords);
            session.set_constraints(handle, fixed, roi);
            return session.deform(rotate, pivot, translate);
        },
        py::arg("V"), py::arg("F"), py::arg("handle"), py::kw_only(), py::arg("fixed") = py::none(),
        py::arg("roi") = py::none(), py::arg("rotate") = py::none(), py::arg("pivot") = "origin",
        py::arg("translate") = py::none(), py::arg("preset") = py::none(),
        "One deformation: the handle moved by the rotation (about the pivot) and then the "
        "translation, the fixed set at rest. Returns the deformed V (#V, 3).");

    py::class_<PyDeformer>(m, "Deformer",
                           "A deformation session: factors once per constraint set, then poses "
                           "by back-substitution.")
        .def(py::init<const py::handle&, const py::handle&, const std::optional<std::string>&,
                      const py::kwargs&>(),
             py::arg("V"), py::arg("F"), py::kw_only(), py::arg("preset") = py::none(),
             "Assembles the Laplacian (and for method='vgl' builds the volumetric graph) of the "
             "mesh V (#V, 3), F (#F, 3) with the options given as keywords.")
        .def("set_constraints", &PyDeformer::set_constraints, py::arg("handle"),
             py::arg("fixed") = py::none(), py::arg("roi") = py::none(),
             "Sets the handle, the fixed set and the region of interest (indices, a boolean "
             "mask or a selection string) and factors the system.")
        .def("deform", &PyDeformer::deform, py::kw_only(), py::arg("rotate") = py::none(),
             py::arg("pivot") = "origin", py::arg("translate") = py::none(),
             "The deformed V (#V, 3) for the handle's rotation and translation.")
        .def("deform_with", &PyDeformer::deform_general, py::arg("transforms"),
             py::arg("handle_targets"), py::arg("fixed_targets") = py::none(),
             "The general solve: transforms (#V, 3, 3) applied to the Laplacian coordinates, "
             "handle_targets (|H|, 3) in the order of handle, fixed_targets (|F|, 3) in the "
             "order of fixed (None: at rest).")
        .def_property_readonly("strength", &PyDeformer::strength,
                               "The current handle's strength field, (#V,).")
        .def_property_readonly("handle", &PyDeformer::handle)
        .def_property_readonly("fixed", &PyDeformer::fixed)
        .def_property_readonly("unknowns", &PyDeformer::unknowns,
                               "The order of the factored system.")
        .def("measure", &PyDeformer::measure, py::arg("deformed"), py::arg("targets"),
             "The comparison metrics of a pose of this session (as lapdeform.measure, on the "
             "session's mesh and handle); targets (|H|, 3) in the order of handle.");

    m.def(
        "strength_field",
        [](const py::handle& V, const py::handle& F, const py::handle& handle, const py::handle& fixed,
           const std::optional<std::string>& preset, const py::kwargs& keywords) {
            const Mesh mesh = mesh_from_arrays(to_positions(V, "V"), to_faces(F));
            const DeformationOptions o = to_options(preset, keywords);
            const StrengthField field = strength_field(mesh, to_indices(handle, "handle", mesh), o.strength,
                                                       to_indices(fixed, "fixed", mesh));
            return py::make_tuple(to_numpy(field.strength), to_numpy(field.distance));
        },
        py::arg("V"), py::arg("F"), py::arg("handle"), py::kw_only(), py::arg("fixed") = py::none(),
        py::arg("preset") = py::none(),
        "The handle's strength field with the distance and falloff options: returns (strength, "
        "distance), each (#V,).");

    m.def(
        "measure",
        [](const py::handle& V, const py::handle& F, const py::handle& deformed, const py::handle& handle,
           const py::handle& targets) {
            const Mesh mesh = mesh_from_arrays(to_positions(V, "V"), to_faces(F));
            return metrics_dict(measure_deformation(mesh, to_positions(deformed, "deformed"),
                                                    to_indices(handle, "handle", mesh),
                                                    to_positions(targets, "targets")));
        },
        py::arg("V"), py::arg("F"), py::arg("deformed"), py::arg("handle"), py::arg("targets"),
        "The comparison metrics of a deformation (handle error, detail residual, volume ratio, "
        "distortions, ARAP energy) as a dict; targets (|H|, 3) in the order of the sorted handle.");

    m.def("compare", &compare_schemes, py::arg("V"), py::arg("F"), py::arg("handle"), py::kw_only(),
          py::arg("fixed") = py::none(), py::arg("roi") = py::none(), py::arg("rotate") = py::none(),
          py::arg("pivot") = "origin", py::arg("translate") = py::none(), py::arg("schemes"),
          py::arg("agreement") = 1e-3, py::arg("weight_factor") = 10.0, py::arg("timed_poses") = 5,
          "One edit under several schemes, measured alike (lapdeform::compare, the driver's "
          "compare): schemes is a list of dicts of option keywords ({\"weights\": \"uniform\"}, "
          "{\"method\": \"vgl\"}); the constraint weights are raised by weight_factor until every "
          "scheme's handle RMS error agrees to agreement (of the bounding-box diagonal). Returns "
          "one dict per scheme: options (every option as the driver spells it, with the weights "
          "settled on), metrics (as lapdeform.measure), setup_ms and pose_ms (the median of "
          "timed_poses poses).");

    m.def("benchmark", &benchmark_edit, py::arg("V"), py::arg("F"), py::arg("handle"),
          py::kw_only(), py::arg("fixed") = py::none(), py::arg("roi") = py::none(),
          py::arg("rotate") = py::none(), py::arg("pivot") = "origin", py::arg("translate") = py::none(), py::arg("poses") = 5,
          py::arg("repetitions") = 3, py::arg("preset") = py::none(),
          "The driver's bench (lapdeform::benchmark): repetitions sessions, each set up anew "
          "and posed poses times towards the edit's transform (pose k of P a fraction k/P of "
          "it). Returns the driver's bench record without the file's and the command line's "
          "entries: vertices, faces, handle_count, fixed_count, configuration (every option as "
          "the driver spells it), repetitions, poses, timings_ms (setup, pose: every time; "
          "setup_median, setup_min, setup_max, pose_median, pose_min, pose_max), memory_mib "
          "(peak_rss, loaded_rss, peak_above_loaded: the process's resident memory) and "
          "last_pose (#V, 3), the full transform's deformation. Keywords as deform's.");

    m.def("_batch_plan", &batch_plan, py::arg("manifest"), py::arg("shard_index") = 0, py::arg("shard_count") = 1,
          "A manifest's groups of edits (lapdeform.batch runs them).");
    m.def("_batch_run_group", &batch_run_group, py::arg("folder"), py::arg("edits"),
          "Runs one group of a batch plan; returns (index, result as JSON) per edit.");

    m.def("options", &option_list,
          "The deformation options: a list of dicts with key, flag, help, default, choices, "
          "range and kind (switch, choice, falloff, real, integer) — the keywords every "
          "function takes.");

    add_curve_bindings(m);
}
