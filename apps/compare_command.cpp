// `lapdeform compare`: the same edit under several weighting schemes, measured alike.

#include "arguments.h"
#include "commands.h"
#include "edit.h"
#include "output.h"
#include "picture.h"

#include <lapdeform/compare.h>
#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/report/comparison.h>
#include <lapdeform/report/records.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace lapdeform::cli {

namespace {

namespace fs = std::filesystem;

// The schemes compared when neither --weights nor --preset names them.
constexpr const char* kDefaultSchemes = "uniform,cotan,mean-value";

struct CompareArguments
{
    EditArguments edit;  // --weights, --interp and --method are lists here
    std::string csv, json, out_dir;
    std::string picture;
    PictureArguments picture_arguments;
};

std::vector<std::string> split(const std::string& text)
{
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ',');)
        parts.push_back(part);
    if (!text.empty() && text.back() == ',')
        parts.emplace_back();
    return parts;
}

// The values of a list option; one not given is `fallback`.
template <class Enum>
std::vector<Enum> parse_list(const char* option, const std::string& text, Enum fallback)
{
    std::vector<Enum> values;
    for (const std::string& name : split(text))
        values.push_back(parse_enum<Enum>(option, name));
    return text.empty() ? std::vector<Enum>{fallback} : values;
}

// The schemes to compare: one per weighting, interpolation and method, in that order, and the
// weighting's name for each ("cotan-clamped" clamps negative cotangents).
struct Rows
{
    std::vector<DeformationOptions> options;
    std::vector<std::string> names;
};

Rows plan_rows(const EditArguments& a, const DeformationOptions& options)
{
    // A list not given is the options' one value, so that `--preset report` runs the report's
    // system exactly; but for the weights, which are three unless a preset names one.
    const std::string weights = !a.text("weights").empty() ? a.text("weights")
                                : a.text("preset").empty() ? std::string(kDefaultSchemes)
                                                   : std::string(to_string(options.laplacian.weighting));
    const auto interps = parse_list("--interp", a.text("interp"), options.interpolation);
    const auto methods = parse_list("--method", a.text("method"), options.method);
    Rows rows;
    for (const std::string& name : split(weights))
    {
        DeformationOptions row = options;
        row.laplacian.clamp_negative = name == "cotan-clamped";
        if (const auto w = from_string<Weighting>(name))
            row.laplacian.weighting = *w;
        else if (row.laplacian.clamp_negative)
            row.laplacian.weighting = Weighting::Cotangent;
        else
            throw InvalidInput("--weights " + quote(weights) + ": unknown scheme " + quote(name) + " (expected " +
                               names_of<Weighting>() + "|cotan-clamped)");
        for (Interpolation i : interps)
            for (Method m : methods)
            {
                row.interpolation = i;
                row.method = m;
                rows.options.push_back(row);
                rows.names.push_back(name);
            }
    }
    if (rows.names.empty())
        throw InvalidInput("--weights: the list of schemes is empty");
    return rows;
}

void run(const CompareArguments& a, const CLI::App& command)
{
    Log log(a.edit.quiet);
    if (command.count("--clamp") > 0)  // each scheme says whether it clamps
        throw InvalidInput("--clamp: compare takes clamping as a scheme; name cotan-clamped in --weights");
    const DeformationOptions options = deformation_options(a.edit);
    const Rows rows = plan_rows(a.edit, options);

    Outputs outputs(a.edit.input);
    if (!a.csv.empty())
        outputs.add(a.csv, "--csv", false);
    if (!a.json.empty())
        outputs.add(a.json, "--json", false);
    if (!a.picture.empty())
    {
        outputs.add(a.picture, "--picture", false);
        if (fs::path(a.picture).extension() != ".png")
            throw InvalidInput("--picture " + quote(a.picture) + ": the picture is written as PNG (.png)");
        check_picture(a.picture_arguments, "--picture");
    }
    // A row's scheme: its weights, interpolation and method, joined by `separator`.
    const auto scheme_name = [&](std::size_t row, const std::string& separator) {
        return rows.names[row] + separator + std::string(to_string(rows.options[row].interpolation)) +
               separator + std::string(to_string(rows.options[row].method));
    };
    const auto mesh_path = [&](std::size_t row) {
        return fs::path(a.out_dir) / (fs::path(a.edit.input).stem().string() + "_" + scheme_name(row, "_") + ".obj");
    };
    if (!a.out_dir.empty())
    {
        std::error_code ec;
        if (!fs::is_directory(a.out_dir, ec))
            throw InvalidInput("--out-dir " + quote(a.out_dir) + ": " +
                               (fs::exists(a.out_dir, ec) ? "is not a directory" : "no such directory"));
        for (std::size_t r = 0; r < rows.names.size(); ++r)
            outputs.add(mesh_path(r), "--out-dir", true);
    }

    const Edit edit = load_edit(a.edit, log);
    // One graph for every vgl row, built before them: its time is not a row's setup.
    std::optional<VolumetricGraph> graph;
    if (std::any_of(rows.options.begin(), rows.options.end(),
                    [](const DeformationOptions& o) { return o.method == Method::Volumetric; }))
    {
        try
        {
            graph = volumetric_graph(edit.file.mesh, options.graph, &log);
        }
        catch (const InvalidInput& e)
        {
            throw InvalidInput("--method vgl: " + printable(a.edit.input) + ": " + e.what());
        }
    }
    ComparisonOptions protocol;
    protocol.progress = &log;
    std::vector<std::string> schemes;  // as the rows' mesh files name them
    for (std::size_t r = 0; r < rows.names.size(); ++r)
        schemes.push_back(scheme_name(r, " "));
    log.name_schemes(std::move(schemes));
    protocol.keep_positions = !a.json.empty() || !a.out_dir.empty() || !a.picture.empty();
    protocol.graph = graph ? &*graph : nullptr;
    const ComparisonEdit compared{edit.handle, edit.fixed, edit.region, edit.transform};
    ComparisonTable table;
    try
    {
        table = compare(edit.file.mesh, compared, rows.options, protocol);
    }
    catch (const InvalidInput& e)
    {
        throw InvalidInput("--handle/--fixed: " + std::string(e.what()));
    }
    for (std::size_t k = 1; k < table.rounds.size(); ++k)
        log.line("compare  handle errors differ by " + report::cell(table.rounds[k - 1].spread) +
                 ": handle weight raised to " + report::cell(table.rounds[k].handle_weight));
    std::cout << report::comparison_table(table, rows.names, report::TableFormat::Markdown);
    std::cout << '\n' << report::comparison_legend(table, compared, protocol);
    if (!a.csv.empty())
        outputs.write_stream(a.csv, [&](std::ostream& out) {
            out << report::comparison_table(table, rows.names, report::TableFormat::Csv);
        });
    if (!a.json.empty())
        write_json(outputs, a.json,
                   report::comparison_json(a.edit.input, edit.file.mesh, compared,
                                           graph ? &*graph : nullptr, table, rows.names));
    if (!a.out_dir.empty())
    {
        Mesh result = edit.file.mesh;
        for (std::size_t r = 0; r < table.rows.size(); ++r)
            write_frame(outputs, mesh_path(r), result, table.rows[r].positions, edit.file);
    }
    if (!a.picture.empty())
    {
        Picture picture;  // one panel per row, the handle in orange
        picture.arguments = a.picture_arguments;
        for (std::size_t r = 0; r < table.rows.size(); ++r)
        {
            const DeformationOptions& o = table.rows[r].options;
            picture.panels.push_back({&edit.file.mesh, table.rows[r].positions, {}, edit.handle,
                                      rows.names[r] + " " + std::string(to_string(o.interpolation)) +
                                          (o.method == Method::Volumetric ? " vgl" : "")});
        }
        outputs.write(a.picture, [&](const auto& to) { write_picture(to, picture); });
    }
    outputs.commit();
}

}  // namespace

void add_compare_command(CLI::App& app)
{
    auto args = std::make_shared<CompareArguments>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "Run one edit under several weighting schemes and measure each alike.");
    cmd->footer("Every row shares the handle, the fixed set, the strength field and the constraint "
                "strength (soft weights, raised until the handle errors agree within " +
                format_number(ComparisonOptions{}.agreement) +
                " of the bounding-box diagonal). The Markdown table goes to stdout.\n"
                "Example: lapdeform compare tiger.obj --handle group:object11 --rotate x:-15 "
                "--weights uniform,cotan,cotan-clamped,mean-value --interp blend,slerp");
    add_edit_options(*cmd, args->edit);
    cmd->get_option("--preset")
        ->description("report: one row, the report's system (uniform weights, hops, linear, "
                      "blend, LU); --weights, --interp, --method lists and other options override it");
    const DeformationOptions report = DeformationOptions::report();
    cmd->get_option("--weights")
        ->description("Comma-separated schemes: " + names_of<Weighting>() + "|cotan-clamped (default " +
                      kDefaultSchemes + "; with --preset report, " +
                      std::string(to_string(report.laplacian.weighting)) + ")");
    cmd->get_option("--interp")
        ->description("Comma-separated: " + names_of<Interpolation>() + " (default " +
                      std::string(to_string(DeformationOptions{}.interpolation)) +
                      "; with --preset report, " + std::string(to_string(report.interpolation)) + ")");
    cmd->get_option("--method")
        ->description("Comma-separated: " + names_of<Method>() + " (default " +
                      std::string(to_string(DeformationOptions{}.method)) + ")");
    cmd->callback([args, cmd] { naming_input(args->edit.input, [&] { run(*args, *cmd); }); });
    cmd->add_option("--csv", args->csv, "Write the table as CSV");
    cmd->add_option("--json", args->json, "Write the rows as JSON");
    cmd->add_option("--out-dir", args->out_dir, "Write each row's deformed mesh into this directory");
    add_picture_options(*cmd, args->picture, args->picture_arguments);
}

}  // namespace lapdeform::cli
