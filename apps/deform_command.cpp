// `lapdeform deform`: load, select, set up once, then one solve per pose.

#include "arguments.h"
#include "commands.h"
#include "output.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/selection.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

namespace lapdeform::cli {

namespace {

namespace fs = std::filesystem;

struct DeformArguments
{
    std::string input;
    std::string output;
    std::vector<std::string> handle;
    std::vector<std::string> fixed;
    std::string rotate;
    std::string pivot = "origin";
    std::string translate;
    std::string preset;
    std::string weights, distance, falloff, interp, solver;
    bool clamp = false;
    double handle_weight = 1.0;
    double fixed_weight = 1.0;
    int frames = 1;
    std::string report;
    bool quiet = false;
};

// Progress lines on stderr, one per phase; `--quiet` silences all but warnings.
class Log
{
  public:
    explicit Log(bool quiet) : quiet_(quiet) {}

    void line(const std::string& text) const
    {
        if (!quiet_)
            std::cerr << text << '\n';
    }

    static void warning(const std::string& text) { std::cerr << "warning: " << text << '\n'; }

  private:
    bool quiet_;
};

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
        catch (const InvalidInput& e)
        {
            throw InvalidInput(std::string(option) + ": " + e.what());
        }
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
}

DeformationOptions options_from(const DeformArguments& a, const CLI::App& command)
{
    DeformationOptions o;
    if (a.preset == "report")
        o = DeformationOptions::report();
    const auto given = [&](const char* name) { return command.get_option(name)->count() > 0; };
    if (given("--weights"))
        o.laplacian.weighting = parse_enum<Weighting>("--weights", a.weights);
    if (given("--clamp"))
        o.laplacian.clamp_negative = a.clamp;
    if (given("--distance"))
        o.strength.distance = parse_enum<DistanceKind>("--distance", a.distance);
    if (given("--falloff"))
        o.strength.falloff = parse_falloff("--falloff", a.falloff);
    if (given("--interp"))
        o.interpolation = parse_enum<Interpolation>("--interp", a.interp);
    if (given("--solver"))
        o.solver = parse_enum<SolverKind>("--solver", a.solver);
    if (given("--handle-weight"))
        o.handle_weight = a.handle_weight;
    if (given("--fixed-weight"))
        o.fixed_weight = a.fixed_weight;
    if (!(o.handle_weight > 0.0) || !std::isfinite(o.handle_weight))
        throw InvalidInput("--handle-weight: must be a positive number");
    if (!(o.fixed_weight > 0.0) || !std::isfinite(o.fixed_weight))
        throw InvalidInput("--fixed-weight: must be a positive number");
    return o;
}

nlohmann::json options_json(const DeformationOptions& o, const DeformArguments& a,
                            const HandleTransform& t)
{
    return {
        {"preset", a.preset.empty() ? "none" : a.preset},
        {"weights", to_string(o.laplacian.weighting)},
        {"normalization", to_string(o.laplacian.normalization)},
        {"clamp_negative", o.laplacian.clamp_negative},
        {"degenerate_triangles", to_string(o.laplacian.degenerate)},
        {"distance", to_string(o.strength.distance)},
        {"falloff", falloff_name(o.strength.falloff)},
        {"interp", to_string(o.interpolation)},
        {"solver", to_string(o.solver)},
        {"handle_weight", o.handle_weight},
        {"fixed_weight", o.fixed_weight},
        {"handle", a.handle},
        {"fixed", a.fixed},
        {"rotate", a.rotate.empty() ? "none" : a.rotate},
        {"pivot", {t.pivot.x(), t.pivot.y(), t.pivot.z()}},
        {"translate", {t.translation.x(), t.translation.y(), t.translation.z()}},
        {"frames", a.frames},
    };
}

void run(const DeformArguments& a, const CLI::App& command)
{
    const Log log(a.quiet);
    const DeformationOptions options = options_from(a, command);
    if (a.frames < 1)
        throw InvalidInput("--frames: must be at least 1");

    // Every path is checked before any work, so a mistake costs nothing and writes nothing.
    const std::vector<fs::path> outputs = frame_paths(a.output, a.frames);
    for (const auto& out : outputs)
        check_output_path(out, a.input, "--output");
    if (!a.report.empty())
        check_output_path(a.report, a.input, "--report");

    Rotation rotation;
    if (!a.rotate.empty())
        rotation = parse_rotation("--rotate", a.rotate);
    const Vec3 translation = a.translate.empty() ? Vec3::Zero() : parse_vec3("--translate", a.translate);
    if (a.pivot != "origin" && a.pivot != "centroid")
        parse_vec3("--pivot", a.pivot);

    auto start = Clock::now();
    const MeshFile file = read_mesh(a.input);
    const double load_ms = milliseconds_since(start);
    for (const auto& notice : file.notices)
        log.line("note: " + notice);
    log.line("load     " + std::to_string(file.mesh.n_vertices()) + " vertices, " +
             std::to_string(file.mesh.n_faces()) + " faces from " + a.input + " in " +
             format_ms(load_ms));

    const VertexIndices handle = union_of(a.handle, file, "--handle");
    const VertexIndices fixed = union_of(a.fixed, file, "--fixed");
    VertexIndices both;
    std::set_intersection(handle.begin(), handle.end(), fixed.begin(), fixed.end(),
                          std::back_inserter(both));
    if (!both.empty())
        throw InvalidInput("--handle and --fixed overlap in " + std::to_string(both.size()) +
                           " vertices (first: vertex " + std::to_string(both.front()) + ")");

    Vec3 pivot = Vec3::Zero();
    if (a.pivot == "centroid")
    {
        for (int i : handle)
            pivot += point(file.mesh, Mesh::VertexHandle(i));
        pivot /= static_cast<double>(handle.size());
    }
    else if (a.pivot != "origin")
        pivot = parse_vec3("--pivot", a.pivot);
    const HandleTransform transform =
        HandleTransform::rotation(rotation.axis, rotation.degrees, pivot, translation);

    start = Clock::now();
    Deformer deformer(file.mesh, options);
    deformer.set_constraints(handle, fixed);
    const double setup_ms = milliseconds_since(start);
    log.line("setup    " + std::to_string(handle.size()) + " handle, " +
             std::to_string(fixed.size()) + " fixed vertices; " + std::string(to_string(options.laplacian.weighting)) +
             " weights, " + std::string(to_string(options.solver)) + " factorisation in " + format_ms(setup_ms));
    const auto& lap = deformer.laplacian();
    if (lap.degenerate_triangles > 0)
        Log::warning(std::to_string(lap.degenerate_triangles) +
                     " degenerate triangle(s) contribute no weight");
    if (deformer.strength().unreachable > 0)
        Log::warning(std::to_string(deformer.strength().unreachable) +
                     " vertices cannot be reached from the handle: strength 0 there");

    std::vector<double> pose_ms;
    double write_ms = 0.0;
    Mesh result = file.mesh;
    for (int k = 0; k < a.frames; ++k)
    {
        const double u = a.frames == 1 ? 1.0 : static_cast<double>(k) / (a.frames - 1);
        start = Clock::now();
        const Positions x =
            deformer.deform(partial_transform(transform, u, options.interpolation));
        pose_ms.push_back(milliseconds_since(start));
        start = Clock::now();
        set_positions(result, x);
        write_mesh(outputs[k], result, file.groups);
        write_ms += milliseconds_since(start);
        if (a.frames <= 10)
            log.line("deform   pose " + std::to_string(k + 1) + "/" + std::to_string(a.frames) +
                     " in " + format_ms(pose_ms.back()) + " -> " + outputs[k].string());
    }
    const double median_ms = median(pose_ms);
    if (a.frames > 10)
        log.line("deform   " + std::to_string(a.frames) + " poses, median " + format_ms(median_ms) +
                 " -> " + outputs.front().string() + " … " + outputs.back().string());

    if (!a.report.empty())
    {
        const nlohmann::json report = {
            {"input", a.input},
            {"outputs", [&] {
                 std::vector<std::string> names;
                 for (const auto& o : outputs)
                     names.push_back(o.string());
                 return names;
             }()},
            {"vertices", file.mesh.n_vertices()},
            {"faces", file.mesh.n_faces()},
            {"handle_count", handle.size()},
            {"fixed_count", fixed.size()},
            {"options", options_json(options, a, transform)},
            {"laplacian",
             {{"degenerate_triangles", lap.degenerate_triangles},
              {"negative_cotangent_weights", lap.negative_weights},
              {"zero_rows", lap.zero_rows.size()}}},
            {"strength",
             {{"max_distance", deformer.strength().max_distance},
              {"unreachable", deformer.strength().unreachable}}},
            {"timings_ms",
             {{"load", load_ms}, {"setup", setup_ms}, {"deform_median", median_ms},
              {"deform", pose_ms}, {"write", write_ms}}},
        };
        write_text(a.report, report.dump(2) + "\n");
        log.line("report   " + a.report);
    }
}

}  // namespace

void add_deform_command(CLI::App& app)
{
    auto args = std::make_shared<DeformArguments>();
    CLI::App* cmd = app.add_subcommand(
        "deform", "Deform a mesh: move a handle, keep the details (Laplacian coordinates).");
    cmd->footer(
        "Selections (SEL): group:NAME (an OBJ g/o group), ids:FILE (0-based vertex indices, "
        "'#' comments), sphere:X,Y,Z,R, box:X0,Y0,Z0,X1,Y1,Z1, all.\n"
        "Defaults are the paper's choices: cotan weights (row-normalised), geodesic distance, "
        "smoothstep falloff, slerp interpolation, cholesky. --preset report gives the report's "
        "system exactly (uniform weights, hops, linear falloff, matrix blend, LU); options given "
        "explicitly override it.\n"
        "Example: lapdeform deform tiger.obj -o raised.obj --handle group:object11 "
        "--rotate x:-15 --preset report");
    cmd->add_option("input", args->input, "Input mesh (.obj, .off, .ply, .stl)")->required();
    cmd->add_option("-o,--output", args->output,
                    "Output mesh; its extension picks the format; with --frames N, a zero-padded "
                    "frame number goes before the extension")
        ->required();
    // One value per occurrence, every occurrence kept: `--handle A --handle B` is the union, and
    // a positional INPUT after `--handle A` stays the input.
    cmd->add_option("--handle", args->handle, "Handle selection SEL (repeatable: the union)")
        ->required()
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    cmd->add_option("--fixed", args->fixed, "Fixed selection SEL (repeatable: the union)")
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    cmd->add_option("--rotate", args->rotate, "Handle rotation AXIS:DEG, AXIS x, y, z or AX,AY,AZ");
    cmd->add_option("--pivot", args->pivot,
                    "Rotation centre: origin (as in the report), centroid (of the handle) or X,Y,Z")
        ->capture_default_str();
    cmd->add_option("--translate", args->translate, "Handle translation DX,DY,DZ after the rotation");
    cmd->add_option("--preset", args->preset, "report: exactly the report's choices")
        ->check(CLI::IsMember({"report"}));
    cmd->add_option("--weights", args->weights, "uniform|cotan|mean-value (default cotan)");
    cmd->add_flag("--clamp", args->clamp, "Clamp negative cotangent weights to zero");
    cmd->add_option("--distance", args->distance, "hops|geodesic (default geodesic)");
    cmd->add_option("--falloff", args->falloff,
                    "linear|sigmoid[:A,B]|smoothstep|none (default smoothstep; sigmoid 56,12)");
    cmd->add_option("--interp", args->interp, "blend|slerp (default slerp)");
    cmd->add_option("--solver", args->solver, "cholesky|lu (default cholesky)");
    cmd->add_option("--handle-weight", args->handle_weight, "Soft-constraint weight of the handle")
        ->capture_default_str();
    cmd->add_option("--fixed-weight", args->fixed_weight, "Soft-constraint weight of the fixed set")
        ->capture_default_str();
    cmd->add_option("--frames", args->frames,
                    "Poses from the identity to the full transform, on one factorisation")
        ->capture_default_str();
    cmd->add_option("--report", args->report, "Write a JSON report of counts, options and timings");
    cmd->add_flag("-q,--quiet", args->quiet, "No progress lines on stderr");
    cmd->callback([args, cmd] { run(*args, *cmd); });
}

}  // namespace lapdeform::cli
