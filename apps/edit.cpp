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

options::EditWords EditArguments::edit_words() const
{
    return options::edit_words_from(words, command, options::Naming::Flag);
}

void add_edit_options(CLI::App& cmd, EditArguments& a)
{
    a.command = cmd.get_name();
    const unsigned command = options::command_bit(a.command);
    cmd.add_option("input", a.input, "Input mesh (.obj, .off, .ply, .stl)")->required();
    for (const options::EditWordSpec& s : options::edit_table())
    {
        if ((s.commands & command) == 0)
            continue;
        const std::string key(s.key);
        CLI::Option* option = nullptr;
        if (s.repeatable)
            // One value per occurrence, every occurrence kept: `--handle A --handle B` is the
            // union, and a positional INPUT after `--handle A` stays the input.
            option = cmd.add_option_function<std::vector<std::string>>(
                            std::string(s.flag),
                            [&a, key](const std::vector<std::string>& texts) { a.words[key] = texts; },
                            std::string(s.help))
                         ->expected(1)
                         ->allow_extra_args(false)
                         ->take_all();
        else
            option = cmd.add_option_function<std::string>(
                std::string(s.flag), [&a, key](const std::string& text) { a.words[key] = {text}; },
                std::string(s.help));
        option->type_name(std::string(s.value_name));
        if ((s.required & command) != 0)
            option->required();
        // A word that stands for others (`--sel` for the selections) excludes them and, met while
        // parsing, lifts their requirement before CLI11 checks it.
        std::vector<CLI::Option*> replaced;
        for (std::string_view other : s.replaces)
            if (CLI::Option* o = cmd.get_option_no_throw(std::string(options::find_edit_key(other)->flag)))
            {
                option->excludes(o);
                replaced.push_back(o);
            }
        if (!replaced.empty())
            option->trigger_on_parse()->each([replaced](const std::string&) {
                for (CLI::Option* o : replaced)
                    o->required(false);
            });
        if (!s.default_text().empty())
            option->default_str(s.default_text());
        if (!s.choices.empty())
            option->check(CLI::IsMember(std::vector<std::string>(s.choices.begin(), s.choices.end())));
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

void naming_input(const std::string& input, const std::function<void()>& command)
{
    try
    {
        command();
    }
    catch (const TooLargeError& e)
    {
        throw SolverError(printable(input) + ": " + options::too_large_message(e, options::Naming::Flag));
    }
    catch (const SolverError& e)
    {
        throw SolverError(printable(input) + ": " + e.what(), e.column());
    }
}

Edit load_edit(const EditArguments& a, const Log& log)
{
    // The words first: a typo costs no load.
    const options::EditWords words = a.edit_words();
    const DeformationOptions options = deformation_options(a);

    Edit edit;
    const auto start = Clock::now();
    ReadOptions read;
    read.non_manifold = words.non_manifold;
    edit.file = read_mesh(a.input, read);
    edit.load_ms = milliseconds_since(start);
    options::ResolvedEdit placed = options::resolve_edit(words, edit.file, options, a.input, options::Naming::Flag);
    edit.handle = std::move(placed.handle);
    edit.fixed = std::move(placed.fixed);
    edit.region = std::move(placed.region);
    // The field has no region: its fixed set alone bounds the strength field.
    if (options::command_bit(a.command) == options::kField)
        edit.region.clear();
    edit.transform = placed.transform;
    edit.rotation = words.rotate;
    edit.translation = words.translate;
    const MeshReport& report = placed.report;

    for (const auto& notice : edit.file.notices)
        log.line("note: " + notice);
    for (const Finding& f : report.findings)
        if (f.severity == Severity::Warning)
            log.warning(f.message);
    // A warning, not a refusal: the result is the one asked for (uniform weights are never
    // negative), and a sweep over weightings with --clamp keeps running.
    if (options.laplacian.clamp_negative && options.laplacian.weighting == Weighting::Uniform)
        log.warning("--clamp: uniform weights are never negative, so there is nothing to clamp");
    log.line("load     " + std::to_string(edit.file.mesh.n_vertices()) + " vertices, " +
             std::to_string(edit.file.mesh.n_faces()) + " faces from " + printable(a.input) + " in " +
             format_ms(edit.load_ms) + "; " + std::to_string(edit.handle.size()) + " handle, " +
             std::to_string(edit.fixed.size()) + " fixed vertices");
    return edit;
}

std::vector<std::filesystem::path> add_frames(Outputs& outputs, const std::string& output, int frames,
                                              const std::string& report)
{
    const auto paths = options::frame_paths(output, frames);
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
