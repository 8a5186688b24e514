#include "edit.h"

#include "arguments.h"
#include "graph_options.h"
#include "output.h"

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>
#include <lapdeform/validation.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>

namespace lapdeform::cli {

void add_edit_options(CLI::App& cmd, EditArguments& a, const EditOptionSet& set)
{
    cmd.add_option("input", a.input, "Input mesh (.obj, .off, .ply, .stl)")->required();
    // One value per occurrence, every occurrence kept: `--handle A --handle B` is the union, and
    // a positional INPUT after `--handle A` stays the input.
    cmd.add_option("--handle", a.handle, "Handle selection SEL (repeatable: the union)")
        ->required()
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    cmd.add_option("--fixed", a.fixed, "Fixed selection SEL (repeatable: the union)")
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    if (set.transform)
    {
        cmd.add_option("--rotate", a.rotate, "Handle rotation AXIS:DEG, AXIS x, y, z or AX,AY,AZ");
        cmd.add_option("--pivot", a.pivot,
                       "Rotation centre: origin (as in the report), centroid (of the handle) or X,Y,Z")
            ->capture_default_str();
        cmd.add_option("--translate", a.translate, "Handle translation DX,DY,DZ after the rotation");
    }
    if (set.solve)
        cmd.add_option("--preset", a.preset, "report: exactly the report's choices")
            ->check(CLI::IsMember({"report"}));
    if (set.weights)
    {
        cmd.add_option("--weights", a.weights, names_of<Weighting>() + " (default cotan)");
        cmd.add_option("--normalization", a.normalization,
                       names_of<Normalization>() + ": divide each Laplacian row by its weight sum "
                                                   "(default row)");
        cmd.add_flag("--clamp", a.clamp, "Clamp negative cotangent weights to zero");
        cmd.add_option("--degenerate", a.degenerate,
                       names_of<DegenerateTriangles>() + ": what degenerate triangles do (default skip)");
    }
    cmd.add_option("--distance", a.distance, names_of<DistanceKind>() + " (default geodesic)");
    cmd.add_option("--falloff", a.falloff,
                   "linear|sigmoid[:A,B]|smoothstep|none (default smoothstep; sigmoid 56,12)");
    if (set.solve)
    {
        cmd.add_option("--interp", a.interp, names_of<Interpolation>() + " (default slerp)");
        cmd.add_option("--solver", a.solver,
                       names_of<SolverKind>() + " (default auto: CHOLMOD when built with it)");
        cmd.add_option("--ordering", a.ordering,
                       names_of<Ordering>() + ": fill-reducing ordering of CHOLMOD (default auto: "
                                              "amd, metis where it pays)");
        cmd.add_option("--constraints", a.constraints,
                       names_of<ConstraintMode>() + ": weighted terms, or the handle and fixed set "
                                                    "held exactly (default soft)");
        cmd.add_option("--method", a.method,
                       names_of<Method>() + ": the surface Laplacian alone, or with the volumetric "
                                            "graph's term (default surface)");
        cmd.add_option("--graph-weight", a.graph_weight,
                       "vgl: weight a0 of the graph term, alpha = a0 |M|/|G|, in [1e-8, 1e8]")
            ->capture_default_str();
        cmd.add_option("--graph-energy", a.graph_energy,
                       names_of<GraphEnergy>() + ": vgl's graph term, the graph Laplacian's "
                                                 "coordinates or its edge vectors (default laplacian)");
        add_graph_options(cmd, a.graph);
        cmd.add_option("--roi", a.region,
                       "Region of interest SEL: only it (and the handle) moves; repeatable")
            ->expected(1)
            ->allow_extra_args(false)
            ->take_all();
        cmd.add_option("--handle-weight", a.handle_weight,
                       "Soft-constraint weight of the handle, in [1e-8, 1e8]")
            ->capture_default_str();
        cmd.add_option("--fixed-weight", a.fixed_weight,
                       "Soft-constraint weight of the fixed set, in [1e-8, 1e8]")
            ->capture_default_str();
        cmd.add_option("--rotation-iterations", a.rotation_iterations,
                       "Local/global refinements: refit every point's rotation to the solution's "
                       "one-ring and solve again, this many times (0: the explicit transforms)")
            ->capture_default_str();
        cmd.add_option("--rotation-tolerance", a.rotation_tolerance,
                       "Stop the refinement early once an iteration moves no point farther than "
                       "this fraction of the bounding-box diagonal (0: every iteration runs)")
            ->capture_default_str();
        cmd.add_flag("--preserve-volume", a.preserve_volume,
                     "Hold every connected part's volume at its rest value: the energy's minimiser "
                     "under that constraint (closed meshes; a few back-substitutions per pose)");
    }
    cmd.add_option("--non-manifold", a.non_manifold,
                   "split|refuse: faces at non-manifold edges or vertices get their own vertex "
                   "copies, or the file is refused")
        ->capture_default_str()
        ->check(CLI::IsMember({"split", "refuse"}));
    cmd.add_flag("-q,--quiet", a.quiet, "No progress lines on stderr");
}

DeformationOptions deformation_options(const EditArguments& a, const CLI::App& command)
{
    DeformationOptions o = a.preset == "report" ? DeformationOptions::report() : DeformationOptions{};
    const auto given = [&](const char* name) {
        const CLI::Option* option = command.get_option_no_throw(name);
        return option != nullptr && option->count() > 0;
    };
    if (given("--weights") && a.weights.find(',') == std::string::npos)
        o.laplacian.weighting = parse_enum<Weighting>("--weights", a.weights);
    if (given("--normalization"))
        o.laplacian.normalization = parse_enum<Normalization>("--normalization", a.normalization);
    if (given("--clamp"))
        o.laplacian.clamp_negative = a.clamp;
    if (given("--degenerate"))
        o.laplacian.degenerate = parse_enum<DegenerateTriangles>("--degenerate", a.degenerate);
    if (given("--distance"))
        o.strength.distance = parse_enum<DistanceKind>("--distance", a.distance);
    if (given("--falloff"))
        o.strength.falloff = parse_falloff("--falloff", a.falloff);
    if (given("--interp") && a.interp.find(',') == std::string::npos)
        o.interpolation = parse_enum<Interpolation>("--interp", a.interp);
    if (given("--solver"))
        o.solver = parse_enum<SolverKind>("--solver", a.solver);
    if (given("--ordering"))
        o.ordering = parse_enum<Ordering>("--ordering", a.ordering);
    if (given("--method") && a.method.find(',') == std::string::npos)
        o.method = parse_enum<Method>("--method", a.method);
    o.graph = a.graph;
    if (given("--graph-weight"))
        o.graph_weight = a.graph_weight;
    if (given("--graph-energy"))
        o.graph_energy = parse_enum<GraphEnergy>("--graph-energy", a.graph_energy);
    if (given("--constraints"))
        o.constraints = parse_enum<ConstraintMode>("--constraints", a.constraints);
    if (!solver_available(o.solver))
        throw InvalidInput("--solver " + std::string(to_string(o.solver)) +
                           ": this lapdeform was built without SuiteSparse (CHOLMOD)");
    if (given("--handle-weight"))
        o.handle_weight = a.handle_weight;
    if (given("--fixed-weight"))
        o.fixed_weight = a.fixed_weight;
    if (given("--rotation-iterations"))
    {
        if (a.rotation_iterations < 0)
            throw InvalidInput("--rotation-iterations: must be at least 0");
        o.rotation_iterations = a.rotation_iterations;
    }
    if (given("--rotation-tolerance"))
    {
        if (!(a.rotation_tolerance >= 0.0) || !std::isfinite(a.rotation_tolerance))
            throw InvalidInput("--rotation-tolerance: must be finite and at least 0");
        o.rotation_tolerance = a.rotation_tolerance;
    }
    if (given("--preserve-volume"))
        o.preserve_volume = a.preserve_volume;
    // Only the viewer can start a refinement later; elsewhere the tolerance would be ignored.
    if (o.rotation_tolerance > 0.0 && o.rotation_iterations == 0 && command.get_name() != "view")
        throw InvalidInput("--rotation-tolerance: needs --rotation-iterations N > 0 (without a "
                           "refinement there is nothing to stop)");
    for (const auto& [name, w] : {std::pair{"--handle-weight", o.handle_weight},
                                  std::pair{"--fixed-weight", o.fixed_weight},
                                  std::pair{"--graph-weight", o.graph_weight}})
        if (!(w >= 1e-8 && w <= 1e8))
            throw InvalidInput(std::string(name) + ": must be in [1e-8, 1e8]");
    return o;
}

void Log::line(const std::string& text) const
{
    if (!quiet_)
        std::cerr << text << '\n';
}

void Log::warning(const std::string& text) { std::cerr << "warning: " << text << '\n'; }

namespace {

VertexIndices union_of(const std::vector<std::string>& specs, const MeshFile& file,
                       const char* option)
{
    VertexIndices all;
    for (const auto& spec : specs)
    {
        try
        {
            const VertexIndices v = select_vertices(spec, file.mesh, file.groups);
            all.insert(all.end(), v.begin(), v.end());
        }
        catch (const Error& e)
        {
            throw InvalidInput(std::string(option) + ": " + e.what());
        }
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
}

}  // namespace

Deformer new_session(const EditArguments& a, const Edit& edit, const DeformationOptions& options)
{
    try
    {
        return Deformer(edit.file.mesh, options);
    }
    catch (const InvalidInput& e)
    {
        if (options.method != Method::Volumetric)
            throw;
        throw InvalidInput("--method vgl: " + a.input + ": " + e.what());
    }
}

Edit load_edit(const EditArguments& a, const Log& log)
{
    // The transform's words first: a typo costs no load.
    Rotation rotation;
    if (!a.rotate.empty())
        rotation = parse_rotation("--rotate", a.rotate);
    const Vec3 translation =
        a.translate.empty() ? Vec3::Zero() : parse_vec3("--translate", a.translate);
    const bool pivot_given = a.pivot != "origin" && a.pivot != "centroid";
    Vec3 pivot = pivot_given ? parse_vec3("--pivot", a.pivot) : Vec3::Zero();

    Edit edit;
    const auto start = Clock::now();
    ReadOptions read;
    read.non_manifold = a.non_manifold == "refuse" ? NonManifoldPolicy::Refuse : NonManifoldPolicy::Split;
    edit.file = read_mesh(a.input, read);
    edit.load_ms = milliseconds_since(start);
    // What `lapdeform check` would say, before anything is solved: errors refuse the mesh,
    // warnings (each handled by a documented policy) are printed once everything is checked.
    ValidationOptions validation;
    validation.degenerate = a.degenerate == "error" ? DegenerateTriangles::Error : DegenerateTriangles::Skip;
    const MeshReport report = validate_mesh(edit.file, validation);
    for (const Finding& f : report.findings)
        if (f.severity == Severity::Error)
            throw InvalidInput(a.input + ": " + f.message);

    if (a.preserve_volume)
    {
        std::size_t boundary = 0;
        for (const auto e : edit.file.mesh.edges())
            boundary += edit.file.mesh.is_boundary(e);
        if (boundary > 0)
            throw InvalidInput("--preserve-volume: " + a.input + ": the mesh has " +
                               std::to_string(boundary) +
                               " boundary edges; only a closed mesh has a volume to hold");
    }

    edit.handle = union_of(a.handle, edit.file, "--handle");
    edit.fixed = union_of(a.fixed, edit.file, "--fixed");
    edit.region = union_of(a.region, edit.file, "--roi");
    VertexIndices both;
    std::set_intersection(edit.handle.begin(), edit.handle.end(), edit.fixed.begin(),
                          edit.fixed.end(), std::back_inserter(both));
    if (!both.empty())
        throw InvalidInput("--handle and --fixed overlap in " + std::to_string(both.size()) +
                           " vertices (first: vertex " + std::to_string(both.front()) + ")");
    if (a.pivot == "centroid")
    {
        for (int i : edit.handle)
            pivot += point(edit.file.mesh, Mesh::VertexHandle(i));
        pivot /= static_cast<double>(edit.handle.size());
    }
    edit.transform = HandleTransform::rotation_about(rotation.axis, rotation.degrees, pivot, translation);

    for (const auto& notice : edit.file.notices)
        log.line("note: " + notice);
    for (const Finding& f : report.findings)
        if (f.severity == Severity::Warning)
            Log::warning(f.message);
    log.line("load     " + std::to_string(edit.file.mesh.n_vertices()) + " vertices, " +
             std::to_string(edit.file.mesh.n_faces()) + " faces from " + a.input + " in " +
             format_ms(edit.load_ms) + "; " + std::to_string(edit.handle.size()) + " handle, " +
             std::to_string(edit.fixed.size()) + " fixed vertices");
    return edit;
}

}  // namespace lapdeform::cli
