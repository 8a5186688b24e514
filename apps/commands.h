#pragma once
// The driver's subcommands. Each registers itself on the top-level app; its callback does the
// work and throws lapdeform::Error on bad input, which main() prints as one line.

#include <CLI/CLI.hpp>

namespace lapdeform::cli {

/// `lapdeform deform INPUT -o OUTPUT …`: the report's interactive session from the command line.
void add_deform_command(CLI::App& app);

/// `lapdeform generate creature|bar -o OUTPUT`: the meshes that meshes/ ships.
void add_generate_command(CLI::App& app);

}  // namespace lapdeform::cli
