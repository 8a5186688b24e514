// `lapdeform compare`: the same edit under several weighting schemes, measured alike.

#include "arguments.h"
#include "commands.h"
#include "edit.h"
#include "graph_options.h"
#include "output.h"
#include "picture.h"
#include "report.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace lapdeform::cli {

namespace {

namespace fs = std::filesystem;

// Poses timed per row; the median is reported.
constexpr int kTimedPoses = 5;
// Rows agree on the constraint strength when their handle RMS errors differ by less than this
// (relative to the bounding-box diagonal).
constexpr double kHandleAgreement = 1e-3;
// The schemes compared when neither --weights nor --preset names them.
constexpr const char* kDefaultSchemes = "uniform,cotan,mean-value";

// The lists as given; an empty one takes its default (see run).
struct CompareArguments
{
    EditArguments edit;
    std::string schemes;
    std::string interps;
    std::string methods;
    std::string csv, json, out_dir;
    std::string picture;
    PictureArguments picture_arguments;
};

// A row's weighting: the Laplacian's weights and whether negative cotangents are clamped.
struct Scheme
{
    std::string name;
    Weighting weighting;
    bool clamp;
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

std::vector<Scheme> parse_schemes(const std::string& text)
{
    std::vector<Scheme> schemes;
    for (const std::string& name : split(text))
    {
        if (name == "cotan-clamped")
            schemes.push_back({name, Weighting::Cotangent, true});
        else if (const auto w = from_string<Weighting>(name))
            schemes.push_back({name, *w, false});
        else
            throw InvalidInput("--weights '" + text + "': unknown scheme '" + name + "' (expected " +
                               names_of<Weighting>() + "|cotan-clamped)");
    }
    if (schemes.empty())
        throw InvalidInput("--weights: the list of schemes is empty");
    return schemes;
}

struct Row
{
    std::string scheme;
    Interpolation interpolation = Interpolation::Slerp;
    Method method = Method::Surface;
    double setup_ms = 0.0;
    double pose_ms = 0.0;
    DeformationMetrics metrics;
    Positions x;
};

// The row's session: on the graph built once for every vgl row (its build time is reported
// apart, so setup_ms compares like with like).
Deformer make_deformer(const Edit& edit, const DeformationOptions& options,
                       const std::optional<VolumetricGraph>& graph)
{
    if (options.method == Method::Volumetric)
        return Deformer(edit.file.mesh, *graph, options);
    return Deformer(edit.file.mesh, options);
}

Row run_row(const Edit& edit, const Scheme& scheme, Interpolation interpolation, Method method,
            DeformationOptions options, const Positions& targets,
            const std::optional<VolumetricGraph>& graph)
{
    options.laplacian.weighting = scheme.weighting;
    options.laplacian.clamp_negative = scheme.clamp;
    options.interpolation = interpolation;
    options.method = method;
    Row row;
    row.scheme = scheme.name;
    row.interpolation = interpolation;
    row.method = method;
    auto start = Clock::now();
    Deformer deformer = make_deformer(edit, options, graph);
    deformer.set_constraints(edit.handle, edit.fixed, edit.region);
    row.setup_ms = milliseconds_since(start);
    std::vector<double> times;
    for (int k = 0; k < kTimedPoses; ++k)
    {
        start = Clock::now();
        row.x = deformer.deform(edit.transform);
        times.push_back(milliseconds_since(start));
    }
    row.pose_ms = median(times);
    row.metrics = measure_deformation(edit.file.mesh, row.x, edit.handle, targets);
    return row;
}

std::string markdown(const std::vector<Row>& rows)
{
    std::ostringstream t;
    t << "| scheme | interp | method |";
    for (const auto& c : metric_columns())
        t << ' ' << c.name << " |";
    t << " setup_ms | pose_ms |\n|---|---|---|";
    for (std::size_t k = 0; k < metric_columns().size() + 2; ++k)
        t << "---:|";
    t << '\n';
    for (const Row& r : rows)
    {
        t << "| " << r.scheme << " | " << to_string(r.interpolation) << " | " << to_string(r.method) << " |";
        for (const auto& c : metric_columns())
            t << ' ' << cell(c.value(r.metrics)) << " |";
        t << ' ' << cell(r.setup_ms) << " | " << cell(r.pose_ms) << " |\n";
    }
    return t.str();
}

std::string csv(const std::vector<Row>& rows)
{
    std::ostringstream t;
    t << "scheme,interp,method";
    for (const auto& c : metric_columns())
        t << ',' << c.name;
    t << ",setup_ms,pose_ms\n";
    t.precision(10);
    for (const Row& r : rows)
    {
        t << r.scheme << ',' << to_string(r.interpolation) << ',' << to_string(r.method);
        for (const auto& c : metric_columns())
        {
            const double v = c.value(r.metrics);
            t << ',';
            if (!std::isnan(v))
                t << v;
        }
        t << ',' << r.setup_ms << ',' << r.pose_ms << '\n';
    }
    return t.str();
}

void run(const CompareArguments& a, const CLI::App& command)
{
    const Log log(a.edit.quiet);
    if (command.count("--clamp") > 0)  // each scheme says whether it clamps
        throw InvalidInput("--clamp: compare takes clamping as a scheme; name cotan-clamped in --weights");
    DeformationOptions options = deformation_options(a.edit, command);
    // A list not given is the options' one value, so that `--preset report` runs the report's
    // system exactly; but for the schemes, which are three unless a preset names one.
    std::string scheme_names = a.schemes;
    if (scheme_names.empty())
        scheme_names = a.edit.preset.empty() ? std::string(kDefaultSchemes)
                                             : std::string(to_string(options.laplacian.weighting));
    const std::vector<Scheme> schemes = parse_schemes(scheme_names);
    std::vector<Interpolation> interps;
    for (const std::string& name : a.interps.empty() ? std::vector<std::string>{std::string(to_string(options.interpolation))}
                                                     : split(a.interps))
        interps.push_back(parse_enum<Interpolation>("--interp", name));
    std::vector<Method> methods;
    for (const std::string& name : a.methods.empty() ? std::vector<std::string>{std::string(to_string(options.method))}
                                                     : split(a.methods))
        methods.push_back(parse_enum<Method>("--method", name));

    Outputs outputs(a.edit.input);
    if (!a.csv.empty())
        outputs.add(a.csv, "--csv", false);
    if (!a.json.empty())
        outputs.add(a.json, "--json", false);
    if (!a.picture.empty())
    {
        outputs.add(a.picture, "--picture", false);
        if (fs::path(a.picture).extension() != ".png")
            throw InvalidInput("--picture '" + a.picture + "': the picture is written as PNG (.png)");
        check_picture(a.picture_arguments, "--picture");
    }
    const auto mesh_path = [&](const std::string& scheme, Interpolation interpolation, Method method) {
        return fs::path(a.out_dir) / (fs::path(a.edit.input).stem().string() + "_" + scheme + "_" +
                                      std::string(to_string(interpolation)) + "_" +
                                      std::string(to_string(method)) + ".obj");
    };
    if (!a.out_dir.empty())
    {
        std::error_code ec;
        if (!fs::is_directory(a.out_dir, ec))
            throw InvalidInput("--out-dir '" + a.out_dir + "': " +
                               (fs::exists(a.out_dir, ec) ? "is not a directory" : "no such directory"));
        for (const Scheme& s : schemes)
            for (Interpolation i : interps)
                for (Method m : methods)
                    outputs.add(mesh_path(s.name, i, m), "--out-dir", true);
    }

    const Edit edit = load_edit(a.edit, log);
    if (edit.handle.size() == edit.file.mesh.n_vertices())
        throw InvalidInput("--handle: covers every vertex, so every scheme returns the rigid motion; "
                           "there is nothing to compare");
    Positions targets(edit.handle.size(), 3);
    for (std::size_t k = 0; k < edit.handle.size(); ++k)
        targets.row(k) = edit.transform.apply(point(edit.file.mesh, Mesh::VertexHandle(edit.handle[k]))).transpose();

    std::optional<VolumetricGraph> graph;
    if (std::find(methods.begin(), methods.end(), Method::Volumetric) != methods.end())
    {
        try
        {
            graph = volumetric_graph(edit.file.mesh, options.graph);
        }
        catch (const InvalidInput& e)
        {
            throw InvalidInput("--method vgl: " + a.edit.input + ": " + e.what());
        }
        log.line("graph    " + graph_summary(graph->statistics));
    }

    // Equal constraint strength: soft constraints, with the weight raised tenfold until every
    // row's handle RMS error is within kHandleAgreement of the others'.
    std::vector<Row> rows;
    while (true)
    {
        rows.clear();
        for (const Scheme& s : schemes)
            for (Interpolation i : interps)
                for (Method m : methods)
                {
                    try
                    {
                        rows.push_back(run_row(edit, s, i, m, options, targets, graph));
                    }
                    catch (const InvalidInput& e)
                    {
                        throw InvalidInput("--handle/--fixed: " + std::string(e.what()));
                    }
                }
        double lo = rows.front().metrics.handle_error_rms, hi = lo;
        for (const Row& r : rows)
        {
            lo = std::min(lo, r.metrics.handle_error_rms);
            hi = std::max(hi, r.metrics.handle_error_rms);
        }
        if (hi - lo <= kHandleAgreement || options.handle_weight * 10.0 > 1e8)
            break;
        options.handle_weight *= 10.0;
        options.fixed_weight = std::min(options.fixed_weight * 10.0, 1e8);
        log.line("compare  handle errors differ by " + cell(hi - lo) + ": handle weight raised to " +
                 cell(options.handle_weight));
    }

    std::cout << markdown(rows);
    std::cout << "\nSame handle (" << edit.handle.size() << " vertices), fixed set ("
              << edit.fixed.size() << "), strength field (" << to_string(options.strength.distance)
              << ", " << falloff_name(options.strength.falloff) << ") and soft-constraint weight ("
              << cell(options.handle_weight) << ") for every row; metrics as in lapdeform/metrics.h; "
              << "pose_ms is the median of " << kTimedPoses << " solves.\n";

    if (!a.csv.empty())
        outputs.write_stream(a.csv, [&](std::ostream& out) { out << csv(rows); });
    if (!a.json.empty())
    {
        nlohmann::json j = {{"input", a.edit.input},
                            {"vertices", edit.file.mesh.n_vertices()},
                            {"handle_count", edit.handle.size()},
                            {"fixed_count", edit.fixed.size()},
                            {"distance", to_string(options.strength.distance)},
                            {"falloff", falloff_name(options.strength.falloff)},
                            {"solver", to_string(options.solver)},
                            {"handle_weight", options.handle_weight},
                            {"rotation_iterations", options.rotation_iterations},
                            {"rotation_tolerance", options.rotation_tolerance},
                            {"preserve_volume", options.preserve_volume},
                            {"graph", graph ? graph_json(graph->statistics) : nlohmann::json()},
                            {"rows", nlohmann::json::array()}};
        for (const Row& r : rows)
            j["rows"].push_back({{"scheme", r.scheme},
                                 {"interp", to_string(r.interpolation)},
                                 {"method", to_string(r.method)},
                                 {"metrics", metrics_json(r.metrics)},
                                 {"swept_volume",
                                  swept_volume_json(edit.file.mesh, r.x, edit.handle, edit.fixed)},
                                 {"timings_ms", {{"setup", r.setup_ms}, {"pose", r.pose_ms}}}});
        outputs.write_json(a.json, j);
    }
    if (!a.out_dir.empty())
    {
        Mesh result = edit.file.mesh;
        for (const Row& r : rows)
        {
            set_positions(result, r.x);
            outputs.write(mesh_path(r.scheme, r.interpolation, r.method),
                          [&](const auto& to) { write_mesh(to, result, edit.file.groups); });
        }
    }
    if (!a.picture.empty())
    {
        // One panel per row, the handle in orange.
        Picture picture;
        picture.arguments = a.picture_arguments;
        for (const Row& r : rows)
            picture.panels.push_back({&edit.file.mesh, r.x, {}, edit.handle,
                                      r.scheme + " " + std::string(to_string(r.interpolation)) +
                                          (r.method == Method::Volumetric ? " vgl" : "")});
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
                "strength (soft weights, raised until the handle errors agree within 1e-3 of the "
                "bounding-box diagonal). The Markdown table goes to stdout.\n"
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
    cmd->callback([args, cmd] {
        CompareArguments a = *args;
        a.schemes = args->edit.weights;
        a.interps = args->edit.interp;
        a.methods = args->edit.method;
        run(a, *cmd);
    });
    cmd->add_option("--csv", args->csv, "Write the table as CSV");
    cmd->add_option("--json", args->json, "Write the rows as JSON");
    cmd->add_option("--out-dir", args->out_dir, "Write each row's deformed mesh into this directory");
    add_picture_options(*cmd, args->picture, args->picture_arguments);
}

}  // namespace lapdeform::cli
