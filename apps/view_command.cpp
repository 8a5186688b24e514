// `lapdeform view`: an interactive session in a window. The session and its actions are the
// model (lapdeform/view/model.h), `--script` its language (lapdeform/view/script.h), the window
// the drawing (lapdeform/view/window.h); this file reads the command line into them.

#include "arguments.h"
#include "commands.h"
#include "edit.h"

#include <lapdeform/errors.h>
#include <lapdeform/view/model.h>
#include <lapdeform/view/script.h>
#include <lapdeform/view/window.h>

#include <fstream>
#include <memory>
#include <optional>

namespace lapdeform::cli {

namespace {

using view::Model;
using view::Script;
using view::Session;

struct ViewArguments
{
    EditArguments edit;
    std::string script;
};

void run(const ViewArguments& a)
{
    Log log(a.edit.quiet);
    // The whole script is read before the mesh: a mistyped line costs no load and no window.
    std::optional<Script> script;
    if (!a.script.empty())
    {
        std::ifstream in(a.script);
        if (!in)
            throw IoError(printable(a.script) + ": cannot open the script");
        script = view::parse_script(in, printable(a.script));
    }

    Edit edit = load_edit(a.edit, log);  // parses the transform, checks the selections as deform does
    const options::EditWords words = a.edit.edit_words();
    Session session;
    session.input = a.edit.input;
    session.handle = words.handle;
    session.fixed = words.fixed;
    session.options = deformation_options(a.edit);
    session.axis = edit.rotation.axis;
    session.degrees = edit.rotation.degrees;
    session.translation = edit.translation;
    session.pivot = options::find_edit_key("pivot")->print(words);
    Model model(std::move(edit.file), session, std::move(edit.handle), std::move(edit.fixed), &log);
    if (!model.ok())
        throw InvalidInput("--handle/--fixed: " + model.status());
    log.line("setup    " + model.status());
    view::run_window(model, script ? &*script : nullptr, [&log](const std::string& text) { log.line(text); });
}

}  // namespace

void add_view_command(CLI::App& app)
{
    auto args = std::make_shared<ViewArguments>();
    CLI::App* cmd = app.add_subcommand(
        "view", "Edit interactively in a window: pick the handle or draw a curve, pose it, switch schemes.");
    cmd->footer("Pose changes re-solve on the existing factorisation; handle and scheme changes "
                "refactor (the time is shown). --script FILE runs one command a frame: rotate "
                "AXIS:DEG, translate DX,DY,DZ, pivot P, handle SEL|none, fixed SEL|none, weights W, "
                "distance D, falloff F, interp I, refine N [TOLERANCE], field on|off, view VIEW, "
                "stroke X Y X Y ...|none (pick a control curve), stroke-pick thin|band [RADIUS], "
                "curve-target I X Y, curve-reach R, curve-shape X Y X Y ... (points in the view's screen plane, "
                "mesh units), save FILE, print, fps N (N ≥ 1 frames, each turning the handle by "
                "half a degree), screenshot FILE.png, quit; # starts a comment.\n"
                "Example: xvfb-run -s '-screen 0 1280x720x24' lapdeform view creature.obj "
                "--handle group:head --script edit.txt");
    add_edit_options(*cmd, args->edit);
    cmd->add_option("--script", args->script,
                    "Run these commands, one a frame, then quit (for tests and measurements)");
    cmd->callback([args] { run(*args); });
}

}  // namespace lapdeform::cli
