#pragma once
// The driver's subcommands. Each registers itself on the top-level app; its callback does the
// work and throws lapdeform::Error on bad input, which main() prints as one line.

#include <lapdeform/strength_field.h>
#include <lapdeform/types.h>

#include <CLI/CLI.hpp>

#include <filesystem>

namespace lapdeform::cli {

/// `lapdeform deform INPUT -o OUTPUT …`: the report's interactive session from the command line.
void add_deform_command(CLI::App& app);

/// `lapdeform curve INPUT -o OUTPUT --curve … --target …`: a control curve driven to target
/// polylines, one mesh per target on one factorisation.
void add_curve_command(CLI::App& app);

/// `lapdeform compare INPUT --handle … --weights a,b,…`: one edit, several schemes, measured alike.
void add_compare_command(CLI::App& app);

/// `lapdeform field INPUT --handle … -o FIELD.ply`: the strength field as vertex colours.
void add_field_command(CLI::App& app);

/// Writes a strength field as a PLY file with viridis vertex colours and `quality` = strength.
void write_field(const std::filesystem::path& path, const Mesh& mesh, const StrengthField& field);

/// `lapdeform check INPUT [--json]`: what validation finds; exit 4 when deform would refuse it.
void add_check_command(CLI::App& app);

/// `lapdeform graph INPUT -o GRAPH.obj`: the volumetric graph as OBJ points and lines.
void add_graph_command(CLI::App& app);
/// `lapdeform view INPUT [--handle …] [--script FILE]`: an interactive session in a window.
void add_view_command(CLI::App& app);

/// Thrown by a command that has printed its verdict and exits with `code` (not an error).
struct ExitStatus
{
    int code;
};

/// `lapdeform bench INPUT --handle … [--poses P] [--repetitions R]`: setup and pose times and the
/// peak memory of one configuration.
void add_bench_command(CLI::App& app);

/// `lapdeform batch MANIFEST [--shard I/N] [--report FILE]`: a manifest of edits, grouped by
/// factorisation (lapdeform::batch).
void add_batch_command(CLI::App& app);

/// `lapdeform generate creature|bar -o OUTPUT`: the meshes that meshes/ ships.
void add_generate_command(CLI::App& app);

}  // namespace lapdeform::cli
