#pragma once
// The volumetric graph's command-line options, shared by every command that builds a graph.

#include <lapdeform/volumetric_graph.h>

#include <CLI/CLI.hpp>

namespace lapdeform::cli {

/// Adds the options of `VolumetricGraphOptions` to `cmd` (group "Volumetric graph"), bound to
/// `options`, whose values are the defaults shown in the help. Values out of range are parse
/// errors naming the option.
void add_graph_options(CLI::App& cmd, VolumetricGraphOptions& options);

}  // namespace lapdeform::cli
