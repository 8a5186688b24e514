// `lapdeform curve`: a control curve driven to target polylines, one factorisation for every frame.

#include "arguments.h"
#include "commands.h"
#include "edit.h"
#include "output.h"

#include <lapdeform/curve.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/names.h>
#include <lapdeform/report/run_records.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

namespace lapdeform::cli {

namespace {

struct CurveArguments
{
    EditArguments edit;
    std::string output;
    std::string curve;
    std::vector<std::string> targets;
    std::string view = "front";
    double stroke_radius = 0.0;
    std::string stroke_pick = std::string(to_string(StrokeOptions{}.pick));
    std::string scale = "on";
    std::string match = std::string(to_string(CurveMatch::ArcLength));
    std::string report;
};

// An option whose values are `Enum`'s names, each described in the help after `what`.
template <class Enum>
void add_enum_option(CLI::App& cmd, const std::string& flag, std::string& value, std::string what)
{
    std::vector<std::string> names;
    for (const EnumName& e : enum_names<Enum>())
    {
        names.emplace_back(e.name);
        what += " " + std::string(e.name) + " (" + std::string(e.description) + ")";
    }
    cmd.add_option(flag, value, what)->check(CLI::IsMember(names))->capture_default_str();
}

// `ids:FILE`, `sequence:FILE`, `path:I,J,K` or `stroke:FILE`, as a curve of `mesh`.
VertexIndices parse_curve(const CurveArguments& a, const Mesh& mesh, const ScreenPlane& view)
{
    const std::size_t colon = a.curve.find(':');
    const std::string kind = a.curve.substr(0, colon);
    const std::string value = colon == std::string::npos ? "" : a.curve.substr(colon + 1);
    try
    {
        if (kind == "ids" || kind == "sequence")
            return curve_from_ids(mesh, read_curve_ids(std::filesystem::path(value)),
                                  kind == "ids" ? CurveAdjacency::Path : CurveAdjacency::Sequence);
        if (kind == "path")
        {
            std::string spaced = value;
            std::replace(spaced.begin(), spaced.end(), ',', ' ');
            std::istringstream in(spaced);
            return curve_from_waypoints(mesh, read_curve_ids(in, "path"));
        }
        if (kind == "stroke")
            return curve_from_stroke(mesh, view, read_polyline(std::filesystem::path(value)),
                                     {a.stroke_radius, *from_string<StrokePick>(a.stroke_pick)});
    }
    catch (const InvalidInput& e)
    {
        throw InvalidInput("--curve " + quote(a.curve) + ": " + e.what());
    }
    throw InvalidInput("--curve " + quote(a.curve) +
                       ": expected ids:FILE, sequence:FILE, path:I,J,K or stroke:FILE");
}

// Every --target: a file, or a folder whose files are frames in name order.
std::vector<std::filesystem::path> target_files(const std::vector<std::string>& targets)
{
    std::vector<std::filesystem::path> files;
    for (const std::string& t : targets)
    {
        std::vector<std::filesystem::path> in_folder;
        if (!std::filesystem::is_directory(t))
            in_folder.emplace_back(t);
        else
        {
            for (const auto& entry : std::filesystem::directory_iterator(t))
                if (entry.is_regular_file())
                    in_folder.push_back(entry.path());
        }
        if (in_folder.empty())
            throw InvalidInput("--target " + quote(t) + ": the folder has no file");
        std::sort(in_folder.begin(), in_folder.end());
        files.insert(files.end(), in_folder.begin(), in_folder.end());
    }
    return files;
}

void run(const CurveArguments& a)
{
    Log log(a.edit.quiet);
    CurveOptions options;
    options.deformation = deformation_options(a.edit);
    options.view = parse_screen_plane(a.view);
    options.transforms = options::parse_curve_scale("--scale", a.scale);
    // Every target is read and every path checked before the mesh is loaded.
    const std::vector<std::filesystem::path> files = target_files(a.targets);
    std::vector<Polyline> targets;
    for (const auto& file : files)
        targets.push_back(read_polyline(file));
    Outputs outputs(a.edit.input);
    const auto frames = add_frames(outputs, a.output, static_cast<int>(targets.size()), a.report);

    const Edit edit = load_edit(a.edit, log);
    const Mesh& mesh = edit.file.mesh;
    const VertexIndices curve = parse_curve(a, mesh, options.view);
    auto start = Clock::now();
    std::optional<CurveDeformer> session;
    try
    {
        session.emplace(mesh, options, &log);
        session->set_curves({curve}, edit.fixed);
    }
    catch (const InvalidInput& e)
    {
        throw InvalidInput((session ? "--curve/--fixed: " : printable(a.edit.input) + ": ") + e.what());
    }
    const double setup_ms = milliseconds_since(start);
    const Deformer& deformer = session->deformer();
    const VertexIndices& fixed = deformer.fixed();
    if (fixed.size() < edit.fixed.size())
        log.line("note: " + std::to_string(edit.fixed.size() - fixed.size()) +
                 " vertices of --fixed are on the curve and follow it");
    log.line("setup    curve of " + std::to_string(curve.size()) + " vertices, " +
             std::to_string(deformer.unknowns()) + " unknowns factored in " + format_ms(setup_ms));

    report::CurveRun run{a.edit.input,
                         {a.curve, a.view, a.scale, a.match, a.edit.edit_words().fixed,
                          a.stroke_radius, a.stroke_pick},
                         {},
                         {edit.load_ms, setup_ms, {}, 0.0}};
    std::vector<double>& pose_ms = run.timings.pose_ms;
    Mesh result = mesh;
    std::vector<std::vector<Polyline>> per_frame;
    for (const Polyline& target : targets)
        per_frame.push_back({target});
    std::size_t done = 0;  // frames handed on: a failure is the next one's
    start = Clock::now();
    const auto each = [&](std::size_t k, const CurvePose& pose) {
        pose_ms.push_back(milliseconds_since(start));
        write_frame(outputs, frames[k], result, pose.positions, edit.file);
        run.frames.push_back(
            {files[k].string(), frames[k].string(), pose.max_error, pose.rms_error});
        log.line("pose     " + std::to_string(k + 1) + "/" + std::to_string(targets.size()) +
                 " in " + format_ms(pose_ms.back()) + ", curve off its target by max " +
                 format_number(pose.max_error) + ", rms " + format_number(pose.rms_error) +
                 " -> " + frames[k].string());
        done = k + 1;
        start = Clock::now();
    };
    try
    {
        session->retarget(per_frame, each, *from_string<CurveMatch>(a.match));
    }
    catch (const InvalidInput& e)
    {
        if (done >= files.size())
            throw;
        throw InvalidInput("--target " + quote(files[done].string()) + ": " + e.what());
    }
    if (!a.report.empty())
        write_json(outputs, a.report, report::curve_json(*session, run));
    commit(outputs, a.report, log);
}

}  // namespace

void add_curve_command(CLI::App& app)
{
    auto args = std::make_shared<CurveArguments>();
    CLI::App* cmd = app.add_subcommand(
        "curve", "Deform a mesh by a control curve driven to target polylines, one mesh a target.");
    cmd->footer(
        "Curves: ids:FILE (vertex ids in order along mesh edges, '#' comments), sequence:FILE "
        "(the same, neighbours not required: a stroke's picked vertices), path:I,J,K "
        "(waypoints joined by shortest paths), stroke:FILE (x y points in --view: one visible "
        "vertex a step along it, or with --stroke-pick band every one within --stroke-radius).\n"
        "Targets: one point a line, x y in --view's plane (front: x right, y up; the curve keeps "
        "its depth) or x y z, matched to the curve by arc length (--match vertices: one point per "
        "curve vertex, as it is). Several --target files, or a "
        "folder of them in name order, are frames: OUTPUT_000.ext, ... on one factorisation.\n"
        "Example: lapdeform curve creature.obj -o curled.obj --curve path:170,2724 --view side "
        "--target curl.txt --fixed group:body");
    add_edit_options(*cmd, args->edit);
    cmd->add_option("-o,--output", args->output, "Output mesh (frames: numbered)")
        ->required();
    cmd->add_option("--curve", args->curve, "Control curve: ids:FILE, sequence:FILE, path:I,J,K or stroke:FILE")
        ->required();
    cmd->add_option("--target", args->targets, "Target polyline file or folder (frames)")
        ->required();
    cmd->add_option("--view", args->view, "Plane of 2D targets: front, side, top, AZ,EL")
        ->capture_default_str();
    cmd->add_option("--stroke-radius", args->stroke_radius,
                    "Screen distance of a stroke's vertices, mesh units (0: the mean edge, half of "
                    "it for band)")
        ->capture_default_str();
    add_enum_option<StrokePick>(*cmd, "--stroke-pick", args->stroke_pick, "A stroke's vertices:");
    add_enum_option<CurveMatch>(*cmd, "--match", args->match, "A target's points:");
    cmd->add_option("--scale", args->scale, "Local transforms' scale: on, off or clamped:MIN,MAX")
        ->capture_default_str();
    cmd->add_option("--report", args->report, "JSON report: options, timings, errors");
    cmd->callback([args] { naming_input(args->edit.input, [&] { run(*args); }); });
}

}  // namespace lapdeform::cli
