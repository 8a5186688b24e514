// `lapdeform view` in a driver built without GLFW, Dear ImGui or lapdeform::render: it fails
// with one line that says so.

#include "commands.h"

#include <lapdeform/errors.h>

namespace lapdeform::cli {

void add_view_command(CLI::App& app)
{
    CLI::App* cmd = app.add_subcommand("view", "Edit interactively in a window (unavailable in this build)");
    cmd->allow_extras();
    cmd->callback([] {
        throw Error("lapdeform view: this lapdeform was built without the viewer (GLFW, Dear ImGui "
                    "or lapdeform::render was not found at configure time; run scripts/install-deps "
                    "and reconfigure)");
    });
}

}  // namespace lapdeform::cli
