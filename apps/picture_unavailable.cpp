// The picture functions of a driver built without lapdeform::render (EGL, OpenGL or libpng was
// not found when it was configured): each fails with one line that says so.

#include "picture.h"

#include <lapdeform/errors.h>

#include <memory>

namespace lapdeform::cli {

namespace {

[[noreturn]] void unavailable(const std::string& what)
{
    throw Error(what + ": this lapdeform was built without pictures (EGL, OpenGL or libpng was "
                       "not found at configure time; run scripts/install-deps and reconfigure)");
}

}  // namespace

void add_picture_options(CLI::App& command, std::string& path, PictureArguments& arguments)
{
    command.add_option("--picture", path, "Write a picture (PNG); unavailable in this build");
    command.add_option("--picture-view", arguments.view, "front|side|top|AZ,EL");
    command.add_option("--picture-size", arguments.size, "W,H");
}

void check_picture(const PictureArguments&, const std::string& option) { unavailable(option); }

void write_picture(const std::filesystem::path& path, const Picture&)
{
    unavailable(path.string());
}

void add_render_command(CLI::App& app)
{
    CLI::App* cmd = app.add_subcommand("render", "Draw meshes to a PNG picture (unavailable in this build)");
    cmd->allow_extras();
    cmd->callback([] { unavailable("lapdeform render"); });
}

}  // namespace lapdeform::cli
