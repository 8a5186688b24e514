#include "edit.h"

#include "arguments.h"
#include "output.h"

#include <lapdeform/errors.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/selection.h>
#include <lapdeform/validation.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <utility>

namespace lapdeform::cli {

namespace {

using options::OptionSpec;

// Help: the table's help, its choices or range; CLI11 adds the value's name and the default.
std::string description(const OptionSpec& s)
{
    std::string text(s.help);
    if (!s.choices.empty())
    {
        text += ": ";
        for (std::size_t k = 0; k < s.choices.size(); ++k)
            text += (k == 0 ? "" : "|") + std::string(s.choices[k].name);
    }
    else if (!s.range_text().empty())
        text += ", in " + s.range_text();
    return text;
}

}  // namespace

std::string EditArguments::text(std::string_view key) const
{
    const auto given_text = given.find(key);
    return given_text == given.end() ? std::string() : given_text->second;
}

void add_edit_options(CLI::App& cmd, EditArguments& a)
{
    a.command = cmd.get_name();
    const unsigned command = options::command_bit(a.command);
    // The field has no transform to apply; a curve edit takes its targets from the curve.
    const bool editing = command != options::kField && command != options::kCurve;
    cmd.add_option("input", a.input, "Input mesh (.obj, .off, .ply, .stl)")->required();
    // One value per occurrence, every occurrence kept: `--handle A --handle B` is the union, and
    // a positional INPUT after `--handle A` stays the input.
    // The viewer can start without a handle: it picks one in its window.
    CLI::Option* handle = cmd.add_option("--handle", a.handle, "Handle selection SEL (repeatable: the union)")
        ->required(command != options::kView)
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    CLI::Option* fixed = cmd.add_option("--fixed", a.fixed, "Fixed selection SEL (repeatable: the union)")
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    if (editing)
    {
        cmd.add_option("--rotate", a.rotate, "Handle rotation AXIS:DEG, AXIS x, y, z or AX,AY,AZ");
        cmd.add_option("--pivot", a.pivot,
                       "Rotation centre: origin (as in the report), centroid (of the handle) or X,Y,Z")
            ->capture_default_str();
        cmd.add_option("--translate", a.translate, "Handle translation DX,DY,DZ after the rotation");
    }
    // The field has no region; the viewer's sessions move the whole mesh.
    CLI::Option* region = nullptr;
    if (command != options::kField && command != options::kView)
        region = cmd.add_option("--roi", a.region,
                                "Region of interest SEL: only it (and the handle) moves; repeatable")
            ->expected(1)
            ->allow_extra_args(false)
            ->take_all();
    // The viewer keeps its selections as words (its handle can be picked again); a curve's
    // handle is the curve.
    if (command != options::kCurve && command != options::kView)
    {
        // Parsed as it is met, so that --handle is no longer required by the time CLI11 checks.
        CLI::Option* sel = cmd.add_option_function<std::string>(
            "--sel",
            [&a, handle](const std::string& path) {
                a.sel = path;
                handle->required(false);
            },
            "A .sel file (one 0, 1 or 2 per vertex: fixed, free, handle) giving the handle, the "
            "fixed set and the region at once")
            ->type_name("FILE")
            ->trigger_on_parse()
            ->excludes(handle)
            ->excludes(fixed);
        if (region != nullptr)
            sel->excludes(region);
    }
    for (const OptionSpec& s : options::option_table())
    {
        if ((s.commands & command) == 0)
            continue;
        const std::string key(s.key);
        CLI::Option* option = nullptr;
        if (s.kind == options::ValueKind::Switch)
            option = cmd.add_flag_function(
                std::string(s.flag), [&a, key](std::int64_t) { a.given[key] = "true"; }, description(s));
        else
            option = cmd.add_option_function<std::string>(
                            std::string(s.flag), [&a, key](const std::string& text) { a.given[key] = text; },
                            description(s))
                         ->type_name(std::string(s.value_name))
                         ->default_str(s.default_text());
        if (!s.group.empty())
            option->group(std::string(s.group));
    }
    cmd.add_option("--non-manifold", a.non_manifold,
                   "split|refuse: faces at non-manifold edges or vertices get their own vertex "
                   "copies, or the file is refused")
        ->capture_default_str()
        ->check(CLI::IsMember({"split", "refuse"}));
    cmd.add_flag("-q,--quiet", a.quiet, "No progress lines on stderr");
}

DeformationOptions deformation_options(const EditArguments& a)
{
    return options::options_from(a.given, a.command, options::Naming::Flag);
}

InvalidInput option_error(const InvalidOption& e, const std::string& context)
{
    return options::option_error(e, options::Naming::Flag, context);
}

namespace {

// The union of an option's selections, the option named in errors.
VertexIndices union_of(const std::vector<std::string>& specs, const MeshFile& file, const char* option)
{
    try
    {
        return select_union(specs, file.mesh, file.groups);
    }
    catch (const Error& e)
    {
        throw InvalidInput(std::string(option) + ": " + e.what());
    }
}

}  // namespace

void naming_input(const std::string& input, const std::function<void()>& command)
{
    try
    {
        command();
    }
    catch (const SolverError& e)
    {
        throw SolverError(input + ": " + e.what(), e.column());
    }
}

Deformer new_session(const EditArguments& a, const Edit& edit, const DeformationOptions& options,
                     ProgressSink* progress)
{
    try
    {
        return Deformer(edit.file.mesh, options, progress);
    }
    catch (const InvalidOption& e)
    {
        throw option_error(e, a.input + ": ");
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
    const options::Pivot pivot = options::parse_pivot("--pivot", a.pivot);

    Edit edit;
    const auto start = Clock::now();
    ReadOptions read;
    read.non_manifold = a.non_manifold == "refuse" ? NonManifoldPolicy::Refuse : NonManifoldPolicy::Split;
    edit.file = read_mesh(a.input, read);
    edit.load_ms = milliseconds_since(start);
    // What `lapdeform check` would say, before anything is solved: errors refuse the mesh,
    // warnings (each handled by a documented policy) are printed once everything is checked.
    const DeformationOptions options = deformation_options(a);
    ValidationOptions validation;
    validation.degenerate = options.laplacian.degenerate;
    validation.weighting = options.laplacian.weighting;
    const MeshReport report = validate_mesh(edit.file, validation);
    for (const Finding& f : report.findings)
        if (f.severity == Severity::Error)
            throw InvalidInput(a.input + ": " + f.message);
    // What the options ask of the mesh, before the selections: the Deformer's own check, early.
    try
    {
        validate(options, edit.file.mesh);
    }
    catch (const InvalidOption& e)
    {
        throw option_error(e, a.input + ": ");
    }

    if (!a.sel.empty())
    {
        SelRoles roles;
        try
        {
            roles = read_sel_file(a.sel, edit.file.mesh.n_vertices());
        }
        catch (const Error& e)
        {
            throw InvalidInput("--sel: " + std::string(e.what()));
        }
        edit.handle = std::move(roles.handle);
        edit.fixed = std::move(roles.fixed);
        // The field has no region: its fixed set alone bounds the strength field.
        if (options::command_bit(a.command) != options::kField)
            edit.region = std::move(roles.roi);
    }
    else
    {
        edit.handle = union_of(a.handle, edit.file, "--handle");
        edit.fixed = union_of(a.fixed, edit.file, "--fixed");
        edit.region = union_of(a.region, edit.file, "--roi");
    }
    VertexIndices both;
    std::set_intersection(edit.handle.begin(), edit.handle.end(), edit.fixed.begin(),
                          edit.fixed.end(), std::back_inserter(both));
    if (!both.empty())
        throw InvalidInput("--handle and --fixed overlap in " + std::to_string(both.size()) +
                           " vertices (first: vertex " + std::to_string(both.front()) + ")");
    edit.transform = HandleTransform::rotation_about(
        rotation.axis, rotation.degrees, pivot.at(positions(edit.file.mesh), edit.handle), translation);
    edit.rotation = rotation;
    edit.translation = translation;

    for (const auto& notice : edit.file.notices)
        log.line("note: " + notice);
    for (const Finding& f : report.findings)
        if (f.severity == Severity::Warning)
            Log::warning(f.message);
    // A warning, not a refusal: the result is the one asked for (uniform weights are never
    // negative), and a sweep over weightings with --clamp keeps running.
    if (options.laplacian.clamp_negative && options.laplacian.weighting == Weighting::Uniform)
        Log::warning("--clamp: uniform weights are never negative, so there is nothing to clamp");
    log.line("load     " + std::to_string(edit.file.mesh.n_vertices()) + " vertices, " +
             std::to_string(edit.file.mesh.n_faces()) + " faces from " + a.input + " in " +
             format_ms(edit.load_ms) + "; " + std::to_string(edit.handle.size()) + " handle, " +
             std::to_string(edit.fixed.size()) + " fixed vertices");
    return edit;
}

std::vector<std::filesystem::path> add_frames(Outputs& outputs, const std::string& output, int frames,
                                              const std::string& report)
{
    const auto paths = frame_paths(output, frames);
    for (const auto& path : paths)
        outputs.add(path, "--output", true);
    if (!report.empty())
        outputs.add(report, "--report", false);
    return paths;
}

void write_frame(Outputs& outputs, const std::filesystem::path& path, Mesh& result,
                 const Positions& x, const MeshFile& source)
{
    set_positions(result, x);
    outputs.write(path, [&](const auto& to) { write_mesh(to, result, source); });
}

void commit(Outputs& outputs, const std::string& report, const Log& log)
{
    outputs.commit();
    if (!report.empty())
        log.line("report   " + report);
}

}  // namespace lapdeform::cli
