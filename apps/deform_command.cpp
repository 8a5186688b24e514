// `lapdeform deform`: load, select, set up once, then one solve per pose.

#include "arguments.h"
#include "commands.h"
#include "edit.h"
#include "edit_view.h"
#include "graph_options.h"
#include "output.h"
#include "picture.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/report/run_records.h>

#include <memory>

namespace lapdeform::cli {

namespace {

struct DeformArguments
{
    EditArguments edit;
    std::string output;
    std::string report;
    std::string field_out;
    std::string picture;
    PictureArguments picture_arguments;
};

void run(DeformArguments a, const CLI::App& command)
{
    Log log(a.edit.quiet);
    const DeformationOptions options = deformation_options(a.edit);
    const options::EditWords words = a.edit.edit_words();

    // Every path is checked before any work, so a mistake costs nothing and writes nothing.
    Outputs outputs(a.edit.input);
    const auto frames = add_frames(outputs, a.output, words.frames, a.report);
    if (!a.field_out.empty())
    {
        outputs.add(a.field_out, "--field-out", true);
        if (std::filesystem::path(a.field_out).extension() != ".ply")
            throw InvalidInput("--field-out " + quote(a.field_out) + ": the field is written as PLY (.ply)");
    }
    if (!a.picture.empty())
    {
        outputs.add(a.picture, "--picture", false);
        if (std::filesystem::path(a.picture).extension() != ".png")
            throw InvalidInput("--picture " + quote(a.picture) + ": the picture is written as PNG (.png)");
        check_picture(a.picture_arguments, "--picture");
    }

    Edit edit = load_edit(a.edit, log);
    const Mesh& mesh = edit.file.mesh;
    if (a.edit.words.count("rotate") == 0 && a.edit.words.count("translate") == 0)
        log.line("note: neither --rotate nor --translate: the handle stays at rest, so the "
                 "result is the rest mesh (the identity edit)");
    if (!a.picture.empty() && command.count("--picture-view") == 0)
        a.picture_arguments.view = view_of_edit(edit.transform);

    auto start = Clock::now();
    Deformer deformer = options::open_session(edit.file.mesh, options, a.edit.input, options::Naming::Flag, &log);
    try
    {
        deformer.set_constraints(edit.handle, edit.fixed, edit.region);
    }
    catch (const InvalidInput& e)
    {
        throw InvalidInput(std::string("--handle/--fixed/--roi: ") + e.what());
    }
    const double setup_ms = milliseconds_since(start);
    log.line("setup    " + std::string(to_string(options.laplacian.weighting)) + " weights, " +
             std::string(to_string(options.strength.distance)) + " " +
             falloff_name(options.strength.falloff) + " strength, " +
             std::string(to_string(deformer.solver().kind())) + " factorisation of " +
             std::to_string(deformer.unknowns()) + " unknowns in " + format_ms(setup_ms));
    if (deformer.strength().unreachable > 0)
        log.warning(std::to_string(deformer.strength().unreachable) +
                    " vertices cannot be reached from the handle: strength 0 there");

    if (!a.field_out.empty())
        outputs.write(a.field_out, [&](const auto& to) { write_field(to, mesh, deformer.strength()); });

    std::vector<double> pose_ms;
    double write_ms = 0.0;
    Positions last;
    PoseStatistics statistics;  // of the last pose
    Mesh result = mesh;
    log.begin(Phase::Frames, words.frames);  // a bar on a terminal for a long animation
    for (int k = 0; k < words.frames; ++k)
    {
        const double u = words.frames == 1 ? 1.0 : static_cast<double>(k) / (words.frames - 1);
        start = Clock::now();
        last = deformer.deform(partial_transform(edit.transform, u), &statistics);
        const Positions& x = last;
        pose_ms.push_back(milliseconds_since(start));
        start = Clock::now();
        write_frame(outputs, frames[k], result, x, edit.file);
        write_ms += milliseconds_since(start);
        if (words.frames <= 10)
            log.line("deform   pose " + std::to_string(k + 1) + "/" + std::to_string(words.frames) +
                     " in " + format_ms(pose_ms.back()) + " -> " + frames[k].string());
        log.advance(static_cast<double>(k + 1) / words.frames);
    }
    log.end(true, {});  // the bar alone: each pose has its line, the median follows
    const double median_ms = median(pose_ms);
    if (options.rotation_iterations > 0)
        log.line("refine   " + std::to_string(statistics.iterations) + " iterations, last step " +
                 format_number(statistics.last_step) + " of the bounding-box diagonal");
    if (options.preserve_volume)
        log.line("volume   held with " + std::to_string(statistics.volume_solves) +
                 " back-substitutions in the last pose");
    if (!a.picture.empty())
    {
        // Before, coloured by the strength field; after (the last pose), with the handle in orange.
        Picture picture;
        picture.arguments = a.picture_arguments;
        picture.panels = {{&mesh, positions(mesh), deformer.strength().strength, {}, "before"},
                          {&mesh, last, {}, edit.handle, "after"}};
        picture.label = "strength";
        outputs.write(a.picture, [&](const auto& to) { write_picture(to, picture); });
        log.line("picture  before and after, viewed from " + a.picture_arguments.view + " -> " + a.picture);
    }
    if (words.frames > 10)
        log.line("deform   " + std::to_string(words.frames) + " poses, median " + format_ms(median_ms) +
                 " -> " + frames.front().string() + " … " + frames.back().string());

    if (!a.report.empty())
    {
        report::DeformationRun run{a.edit.input, {}, a.edit.text("preset"), words, edit.region,
                                   edit.transform, std::move(last), statistics,
                                   {edit.load_ms, setup_ms, pose_ms, write_ms}};
        for (const auto& f : frames)
            run.outputs.push_back(f.string());
        write_json(outputs, a.report, report::deformation_json(deformer, run));
    }
    commit(outputs, a.report, log);
}

}  // namespace

void add_deform_command(CLI::App& app)
{
    auto args = std::make_shared<DeformArguments>();
    CLI::App* cmd = app.add_subcommand(
        "deform", "Deform a mesh: move a handle, keep the details (Laplacian coordinates).");
    cmd->footer(
        "Selections (SEL): group:NAME (an OBJ g/o group), ids:FILE (0-based vertex indices, "
        "'#' comments), sphere:X,Y,Z,R, box:X0,Y0,Z0,X1,Y1,Z1, slab:AXIS,T0,T1 (the fraction "
        "[T0, T1] of the bounding box along x, y, z or longest), all.\n"
        "Defaults are the paper's choices: cotan weights (row-normalised), geodesic distance, "
        "smoothstep falloff, slerp interpolation, soft constraints, the fastest Cholesky built "
        "(auto). --preset report gives the report's "
        "system exactly (uniform weights, hops, linear falloff, matrix blend, LU); options given "
        "explicitly override it.\n"
        "Example: lapdeform deform tiger.obj -o raised.obj --handle group:object11 "
        "--rotate x:-15 --preset report");
    add_edit_options(*cmd, args->edit);
    cmd->add_option("-o,--output", args->output,
                    "Output mesh; its extension picks the format; with --frames N, a zero-padded "
                    "frame number goes before the extension")
        ->required();
    cmd->add_option("--report", args->report,
                    "Write a JSON report of counts, options, timings and the last pose's metrics");
    cmd->add_option("--field-out", args->field_out,
                    "Write the strength field as PLY vertex colours and quality");
    add_picture_options(*cmd, args->picture, args->picture_arguments);
    cmd->callback([args, cmd] { naming_input(args->edit.input, [&] { run(*args, *cmd); }); });
}

}  // namespace lapdeform::cli
