#include "picture.h"

#include <lapdeform/errors.h>
#include <lapdeform/render.h>

namespace lapdeform::cli {

namespace {

RenderOptions render_options(const PictureArguments& arguments, const Scene& scene)
{
    RenderOptions o;
    o.view = parse_view(arguments.view);
    o.wireframe = arguments.wireframe;
    const PictureSize size =
        arguments.size.empty() ? default_picture_size(scene) : parse_picture_size(arguments.size);
    o.width = size.width;
    o.height = size.height;
    return o;
}

}  // namespace

void add_picture_options(CLI::App& command, std::string& path, PictureArguments& arguments)
{
    command.add_option("--picture", path,
                       "Write a picture (PNG) of the edit, drawn offscreen with OpenGL");
    command.add_option("--picture-view", arguments.view,
                       "The picture's camera: front (from +z), side (from +x), top (from +y) or "
                       "AZ,EL in degrees")
        ->capture_default_str();
    command.add_option("--picture-size", arguments.size,
                       "The picture's W,H in pixels (default 400 x 400 per panel)");
}

void check_picture(const PictureArguments& arguments, const std::string& option)
{
    try
    {
        render_options(arguments, Scene());
    }
    catch (const InvalidInput& e)
    {
        throw InvalidInput(option + ": " + e.what());
    }
}

void write_picture(const std::filesystem::path& path, const Picture& picture)
{
    Scene scene;
    for (const PicturePanel& p : picture.panels)
        scene.panels.push_back({p.positions, triangles(*p.mesh), p.scalar, p.highlight, p.title});
    scene.legend = {picture.lo, picture.hi, picture.label};
    write_png(path, render_scene(scene, render_options(picture.arguments, scene)));
}

}  // namespace lapdeform::cli
