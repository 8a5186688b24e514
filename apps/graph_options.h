#pragma once
// The volumetric graph's command-line options, shared by every command that builds a graph.

#include <lapdeform/volumetric_graph.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace lapdeform::cli {

/// Adds the options of `VolumetricGraphOptions` to `cmd` (group "Volumetric graph"), bound to
/// `options`, whose values are the defaults shown in the help. Values out of range are parse
/// errors naming the option.
void add_graph_options(CLI::App& cmd, VolumetricGraphOptions& options);

/// The options that differ from the defaults, as the flags `add_graph_options` parses
/// (" --lattice-spacing 0.5 …", each with a leading space; empty for the defaults).
std::string graph_flags(const VolumetricGraphOptions& options);

/// "N surface, N inner-shell, N lattice, N outer-shell points; E edges; C components; built in T".
std::string graph_summary(const GraphStatistics& statistics);

/// The statistics as a report's JSON object.
nlohmann::json graph_json(const GraphStatistics& statistics);

}  // namespace lapdeform::cli
