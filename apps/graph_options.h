#pragma once
// The volumetric graph's command-line options for `lapdeform graph`.

#include <lapdeform/volumetric_graph.h>

#include <CLI/CLI.hpp>

namespace lapdeform::cli {

/// Adds the option table's `VolumetricGraphOptions` options to `cmd` (group "Volumetric
/// graph"), setting `options`, whose values are the defaults shown in the help. Values that do
/// not parse are parse errors naming the option; values out of range are `validate`'s to refuse.
void add_graph_options(CLI::App& cmd, VolumetricGraphOptions& options);

}  // namespace lapdeform::cli
