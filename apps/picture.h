#pragma once
// Pictures from the driver's commands (`render`, and `--picture` of deform and compare). The
// functions live in picture.cpp when lapdeform::render was built, and in picture_unavailable.cpp
// otherwise, where each fails with one line saying so; the commands do not depend on which.

#include <lapdeform/types.h>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace lapdeform::cli {

/// The command-line words of a picture, before they are checked.
struct PictureArguments
{
    std::string view = "front";  ///< front|side|top|AZ,EL
    std::string size;            ///< W,H; empty: 400 × 400 per panel, plus the colour bar
    bool wireframe = false;
};

/// One mesh of a picture, as the commands hand it over.
struct PicturePanel
{
    const Mesh* mesh = nullptr;   ///< its triangles (it outlives the picture)
    Positions positions;          ///< #V × 3 (the mesh's own, or a pose of it)
    std::vector<double> scalar;   ///< #V values, or empty
    VertexIndices highlight;      ///< e.g. the handle
    std::string title;
};

/// A checked picture request.
struct Picture
{
    PictureArguments arguments;
    std::vector<PicturePanel> panels;
    double lo = 0.0, hi = 1.0;  ///< the colour bar's range (used when a panel has a scalar)
    std::string label;          ///< the colour bar's label
};

/// Adds `--picture FILE.png`, `--picture-view VIEW` and `--picture-size W,H` to a command.
void add_picture_options(CLI::App& command, std::string& path, PictureArguments& arguments);

/// Checks the view and size words (before any work is done) and that pictures can be made.
/// \throw InvalidInput naming `option` and the value; Error when lapdeform::render is absent.
void check_picture(const PictureArguments& arguments, const std::string& option);

/// Draws `picture` and writes it as PNG to `path`.
/// \throw InvalidInput, RenderError or IoError naming the problem.
void write_picture(const std::filesystem::path& path, const Picture& picture);

/// `lapdeform render MESH... -o PICTURE.png …`
void add_render_command(CLI::App& app);

}  // namespace lapdeform::cli
