#include "graph_options.h"

#include "output.h"

#include <lapdeform/names.h>

#include <string>
#include <vector>

namespace lapdeform::cli {

void add_graph_options(CLI::App& cmd, VolumetricGraphOptions& options)
{
    const std::string group = "Volumetric graph";
    auto fraction = [&](const char* name, double& value, const char* help, const CLI::Validator& check) {
        cmd.add_option(name, value, help)->group(group)->check(check)->capture_default_str();
    };
    fraction("--inner-fraction", options.inner_thickness_fraction,
             "Inner shell target offset, as a fraction of the local thickness", CLI::PositiveNumber);
    fraction("--inner-max-offset", options.inner_max_offset,
             "Cap of the inner offset, as a fraction of the bounding-box diagonal", CLI::PositiveNumber);
    fraction("--outer-fraction", options.outer_thickness_fraction,
             "Outer shell target offset, as a fraction of the free space outside", CLI::PositiveNumber);
    fraction("--outer-max-offset", options.outer_max_offset,
             "Cap of the outer offset, as a fraction of the bounding-box diagonal (0: no outer shell)",
             CLI::NonNegativeNumber);
    fraction("--offset-slope", options.offset_slope,
             "Target offsets grow by at most this much per unit of distance along the edges",
             CLI::NonNegativeNumber);
    cmd.add_option("--offset-steps", options.offset_steps, "Steps from the surface to the target offset")
        ->group(group)
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd.add_option("--step-refinements", options.step_refinements,
                   "Halvings of a vertex's step after an undone step, before it stops")
        ->group(group)
        ->check(CLI::Range(0, 10))
        ->capture_default_str();
    fraction("--lattice-spacing", options.lattice_spacing,
             "BCC lattice spacing, relative to the inner shell's mean edge length", CLI::PositiveNumber);
    fraction("--lattice-budget", options.lattice_budget,
             "At most about this many lattice nodes per surface vertex (0: no limit)", CLI::NonNegativeNumber);
    fraction("--lattice-clearance", options.lattice_clearance,
             "Lattice nodes closer than this x spacing to the inner shell are dropped", CLI::NonNegativeNumber);
    fraction("--shell-radius", options.shell_connection_radius,
             "Lattice nodes join the inner-shell vertices within this x spacing", CLI::PositiveNumber);
    std::vector<std::string> weightings;
    for (GraphWeighting w : {GraphWeighting::InverseLength, GraphWeighting::Uniform})
        weightings.emplace_back(to_string(w));
    cmd.add_option_function<std::string>(
           "--graph-weights",
           [&options](const std::string& name) { options.weighting = *from_string<GraphWeighting>(name); },
           names_of<GraphWeighting>() + ": graph Laplacian weights")
        ->group(group)
        ->check(CLI::IsMember(weightings))
        ->default_str(std::string(to_string(options.weighting)));
}

std::string graph_summary(const GraphStatistics& s)
{
    return std::to_string(s.surface_points) + " surface, " + std::to_string(s.inner_points) +
           " inner-shell, " + std::to_string(s.lattice_points) + " lattice, " +
           std::to_string(s.outer_points) + " outer-shell points; " + std::to_string(s.edges) +
           " edges; " + std::to_string(s.components) +
           (s.components == 1 ? " component" : " components") + "; built in " + format_ms(s.build_ms);
}

nlohmann::json graph_json(const GraphStatistics& s)
{
    const auto reached = [](const OffsetReached& r) {
        return nlohmann::json{{"min", r.min}, {"mean", r.mean}, {"max", r.max}, {"target_mean", r.target_mean}};
    };
    return {{"surface_points", s.surface_points},
            {"inner_points", s.inner_points},
            {"lattice_points", s.lattice_points},
            {"outer_points", s.outer_points},
            {"edges", s.edges},
            {"components", s.components},
            {"lattice_spacing", s.lattice_spacing},
            {"undone_steps", s.undone_steps},
            {"inner_offset_reached", reached(s.inner)},
            {"outer_offset_reached", reached(s.outer)},
            {"build_ms", s.build_ms}};
}

}  // namespace lapdeform::cli
