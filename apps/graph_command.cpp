// `lapdeform graph`: the volumetric graph of a closed mesh, as OBJ points and lines.

#include "commands.h"
#include "edit.h"
#include "graph_options.h"
#include "output.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/names.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/report/records.h>
#include <lapdeform/volumetric_graph.h>

#include <cstdio>
#include <memory>

namespace lapdeform::cli {

namespace {

struct GraphArguments
{
    std::string input;
    std::string output;
    VolumetricGraphOptions options;
    bool quiet = false;
};

std::string reached(const OffsetReached& r)
{
    char text[128];
    std::snprintf(text, sizeof text, "%.2f / %.2f / %.2f of the target (mean target %.4g)", r.min, r.mean, r.max,
                  r.target_mean);
    return text;
}

void run(const GraphArguments& a)
{
    try
    {
        validate(a.options);
    }
    catch (const InvalidOption& e)
    {
        // The table knows the graph's fields by their place in `DeformationOptions`.
        throw options::option_error(InvalidOption("DeformationOptions", "graph." + e.field(), e.reason()),
                                    options::Naming::Flag);
    }
    const Log log(a.quiet);
    Outputs outputs(a.input);
    outputs.add(a.output, "--output", true);
    if (std::filesystem::path(a.output).extension() != ".obj")
        throw InvalidInput("--output " + quote(a.output) + ": the graph is written as OBJ points and lines (.obj)");
    const auto start = Clock::now();
    const MeshFile file = read_mesh(a.input);
    const double load_ms = milliseconds_since(start);
    VolumetricGraph graph;
    try
    {
        graph = volumetric_graph(file.mesh, a.options);
    }
    catch (const InvalidInput& e)
    {
        throw InvalidInput(printable(a.input) + ": " + e.what());
    }
    // Printed only now, so that a refused mesh prints one line.
    log.line("load     " + std::to_string(file.mesh.n_vertices()) + " vertices, " +
             std::to_string(file.mesh.n_faces()) + " faces from " + printable(a.input) + " in " + format_ms(load_ms));
    const GraphStatistics& s = graph.statistics;
    log.line("graph    " + report::graph_summary(s));
    log.line("inner    offset reached " + reached(s.inner) + "; " + std::to_string(s.undone_steps) +
             " steps undone");
    if (s.surface_intersections > 0)
        log.warning(std::to_string(s.surface_intersections) +
                    " pairs of the mesh's triangles intersect each other: the shells keep them");
    if (s.outer_points > 0)
        log.line("outer    offset reached " + reached(s.outer));
    char spacing[64];
    std::snprintf(spacing, sizeof spacing, "%.4g", s.lattice_spacing);
    log.line("lattice  BCC spacing " + std::string(spacing) + ", " + std::string(to_string(a.options.weighting)) +
             " weights");
    outputs.write_stream(a.output,
                         [&](std::ostream& out) { write_graph_obj(out, graph, a.output); });
    outputs.commit();
    log.line("write    " + a.output);
}

}  // namespace

void add_graph_command(CLI::App& app)
{
    auto args = std::make_shared<GraphArguments>();
    CLI::App* cmd = app.add_subcommand(
        "graph", "Build the volumetric graph of a closed mesh (Zhou et al. 2005) and write it as OBJ points and lines.");
    cmd->add_option("input", args->input, "Closed triangle mesh (.obj, .off, .ply, .stl)")->required();
    cmd->add_option("-o,--output", args->output, "Output OBJ: one v per graph point, one l per edge")->required();
    cmd->add_flag("-q,--quiet", args->quiet, "No progress lines");
    add_graph_options(*cmd, args->options);
    cmd->callback([args] { run(*args); });
}

}  // namespace lapdeform::cli
