#include "picture.h"

#include <lapdeform/errors.h>
#include <lapdeform/render.h>

#include <charconv>

namespace lapdeform::cli {

namespace {

// Pixels of a panel when no size is given.
constexpr int kPanelPixels = 400;
// The colour bar's strip (render.h draws it in the rightmost pixels).
constexpr int kLegendPixels = 110;

int parse_pixels(std::string_view text, bool& ok)
{
    int value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    ok = ok && error == std::errc() && end == text.data() + text.size();
    return value;
}

RenderOptions render_options(const Picture& picture)
{
    RenderOptions o;
    o.view = parse_view(picture.arguments.view);
    o.wireframe = picture.arguments.wireframe;
    bool legend = false;
    for (const PicturePanel& p : picture.panels)
        legend = legend || !p.scalar.empty();
    o.width = kPanelPixels * static_cast<int>(picture.panels.size()) + (legend ? kLegendPixels : 0);
    o.height = kPanelPixels;
    if (!picture.arguments.size.empty())
    {
        const std::string& s = picture.arguments.size;
        const std::size_t comma = s.find(',');
        bool ok = comma != std::string::npos;
        if (ok)
        {
            o.width = parse_pixels(std::string_view(s).substr(0, comma), ok);
            o.height = parse_pixels(std::string_view(s).substr(comma + 1), ok);
        }
        if (!ok || o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
            throw InvalidInput("size " + quote(s) + ": expected W,H in pixels, each in [16, 8192]");
    }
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
    Picture probe;
    probe.arguments = arguments;
    try
    {
        render_options(probe);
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
    write_png(path, render_scene(scene, render_options(picture)));
}

}  // namespace lapdeform::cli
