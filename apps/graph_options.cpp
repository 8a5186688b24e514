#include "graph_options.h"

#include "output.h"

#include <lapdeform/names.h>

#include <cmath>
#include <string>
#include <vector>

namespace lapdeform::cli {

namespace {

// The graph's numeric options, one table for the parser and for `graph_flags`.
struct RealOption
{
    const char* name;
    double VolumetricGraphOptions::*member;
    const char* help;
    bool zero_allowed;
};

struct WholeOption
{
    const char* name;
    int VolumetricGraphOptions::*member;
    const char* help;
    int min;
    int max;
};

constexpr RealOption kRealOptions[] = {
    {"--inner-fraction", &VolumetricGraphOptions::inner_thickness_fraction,
     "Inner shell target offset, as a fraction of the local thickness", false},
    {"--inner-max-offset", &VolumetricGraphOptions::inner_max_offset,
     "Cap of the inner offset, as a fraction of the bounding-box diagonal", false},
    {"--outer-fraction", &VolumetricGraphOptions::outer_thickness_fraction,
     "Outer shell target offset, as a fraction of the free space outside", false},
    {"--outer-max-offset", &VolumetricGraphOptions::outer_max_offset,
     "Cap of the outer offset, as a fraction of the bounding-box diagonal (0: no outer shell)", true},
    {"--offset-slope", &VolumetricGraphOptions::offset_slope,
     "Target offsets grow by at most this much per unit of distance along the edges", true},
    {"--lattice-spacing", &VolumetricGraphOptions::lattice_spacing,
     "BCC lattice spacing, relative to the inner shell's mean edge length", false},
    {"--lattice-budget", &VolumetricGraphOptions::lattice_budget,
     "At most about this many lattice nodes per surface vertex (0: no limit)", true},
    {"--lattice-clearance", &VolumetricGraphOptions::lattice_clearance,
     "Lattice nodes closer than this x spacing to the inner shell are dropped", true},
    {"--shell-radius", &VolumetricGraphOptions::shell_connection_radius,
     "Lattice nodes join the inner-shell vertices within this x spacing", false},
};

constexpr WholeOption kWholeOptions[] = {
    {"--offset-steps", &VolumetricGraphOptions::offset_steps, "Steps from the surface to the target offset", 1, 1000},
    {"--step-refinements", &VolumetricGraphOptions::step_refinements,
     "Halvings of a vertex's step after an undone step, before it stops", 0, 10},
};

}  // namespace

void add_graph_options(CLI::App& cmd, VolumetricGraphOptions& options)
{
    const std::string group = "Volumetric graph";
    for (const RealOption& o : kRealOptions)
        cmd.add_option(o.name, options.*o.member, o.help)
            ->group(group)
            ->check(o.zero_allowed ? CLI::NonNegativeNumber : CLI::PositiveNumber)
            ->capture_default_str();
    for (const WholeOption& o : kWholeOptions)
        cmd.add_option(o.name, options.*o.member, o.help)
            ->group(group)
            ->check(CLI::Range(o.min, o.max))
            ->capture_default_str();
    cmd.add_option("--shell-fraction", options.shell_fraction,
                   "Shell vertices per surface vertex: the shells offset the surface simplified to this fraction "
                   "of its vertices (1: the surface itself)")
        ->group(group)
        ->check(CLI::Range(std::nextafter(0.0, 1.0), 1.0))
        ->capture_default_str();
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

std::string graph_flags(const VolumetricGraphOptions& options)
{
    const VolumetricGraphOptions defaults;
    std::string flags;
    for (const RealOption& o : kRealOptions)
        if (options.*o.member != defaults.*o.member)
            flags += std::string(" ") + o.name + " " + format_exact(options.*o.member);
    for (const WholeOption& o : kWholeOptions)
        if (options.*o.member != defaults.*o.member)
            flags += std::string(" ") + o.name + " " + std::to_string(options.*o.member);
    if (options.shell_fraction != defaults.shell_fraction)
        flags += " --shell-fraction " + format_exact(options.shell_fraction);
    if (options.weighting != defaults.weighting)
        flags += " --graph-weights " + std::string(to_string(options.weighting));
    return flags;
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
