#pragma once
// The volumetric graph's command-line options for `lapdeform graph`, and its statistics as text.

#include <lapdeform/volumetric_graph.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace lapdeform::cli {

/// Adds the option table's `VolumetricGraphOptions` options to `cmd` (group "Volumetric
/// graph"), setting `options`, whose values are the defaults shown in the help. Values that do
/// not parse are parse errors naming the option; values out of range are `validate`'s to refuse.
void add_graph_options(CLI::App& cmd, VolumetricGraphOptions& options);

/// "N surface, N inner-shell, N lattice, N outer-shell points; E edges; C components; built in T".
std::string graph_summary(const GraphStatistics& statistics);

/// The statistics as a report's JSON object.
nlohmann::json graph_json(const GraphStatistics& statistics);

}  // namespace lapdeform::cli
