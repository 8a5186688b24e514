// `lapdeform render`: meshes side by side in one PNG picture, under one camera.

#include "edit.h"
#include "output.h"
#include "picture.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/selection.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <tuple>
#include <sstream>

namespace lapdeform::cli {

namespace {

struct RenderArguments
{
    std::vector<std::string> inputs;
    std::string output;
    std::vector<std::string> fields;
    std::string scalar;
    std::string range;
    std::string label;
    std::string titles;
    std::vector<std::string> highlight;
    PictureArguments picture;
    bool quiet = false;
};

std::vector<std::string> split_commas(const std::string& text)
{
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ',');)
        parts.push_back(part);
    return parts;
}

// "LO,HI" with LO < HI, both finite.
std::pair<double, double> parse_range(const std::string& text)
{
    const std::vector<std::string> parts = split_commas(text);
    double v[2] = {0.0, 0.0};
    bool ok = parts.size() == 2;
    for (std::size_t k = 0; ok && k < 2; ++k)
    {
        const char* end = parts[k].data() + parts[k].size();
        const auto [ptr, error] = std::from_chars(parts[k].data(), end, v[k]);
        ok = error == std::errc() && ptr == end && std::isfinite(v[k]);
    }
    if (!ok || !(v[0] < v[1]))
        throw InvalidInput("--range " + quote(text) + ": expected LO,HI with LO < HI");
    return {v[0], v[1]};
}

// The per-vertex values of each panel, and the colour bar's default label.
std::vector<std::vector<double>> scalars(const RenderArguments& a,
                                         const std::vector<std::unique_ptr<MeshFile>>& meshes,
                                         std::string& label)
{
    std::vector<std::vector<double>> values(meshes.size());
    if (!a.fields.empty())
    {
        if (a.fields.size() != 1 && a.fields.size() != meshes.size())
            throw InvalidInput("--field: " + std::to_string(a.fields.size()) + " fields for " +
                               std::to_string(meshes.size()) + " meshes (give one, or one per mesh)");
        for (std::size_t k = 0; k < meshes.size(); ++k)
        {
            const std::string& name = a.fields[a.fields.size() == 1 ? 0 : k];
            if (k == 0 || a.fields.size() > 1)
                values[k] = read_mesh(name).quality;
            else
                values[k] = values[0];
            if (values[k].empty())
                throw InvalidInput("--field " + quote(name) + ": has no vertex property 'quality' (write "
                                   "one with lapdeform field or deform --field-out)");
            if (values[k].size() != meshes[k]->mesh.n_vertices())
                throw InvalidInput("--field " + quote(name) + ": has " + std::to_string(values[k].size()) +
                                   " vertices, " + printable(a.inputs[k]) + " has " +
                                   std::to_string(meshes[k]->mesh.n_vertices()));
        }
        label = "strength";
    }
    else if (a.scalar == "quality")
    {
        for (std::size_t k = 0; k < meshes.size(); ++k)
        {
            if (meshes[k]->quality.empty())
                throw InvalidInput("--scalar quality: " + printable(a.inputs[k]) +
                                   " has no PLY vertex property 'quality'");
            values[k] = meshes[k]->quality;
        }
        label = "quality";
    }
    else if (a.scalar == "displacement")
    {
        const Positions rest = positions(meshes.front()->mesh);
        for (std::size_t k = 0; k < meshes.size(); ++k)
        {
            const Positions x = positions(meshes[k]->mesh);
            if (x.rows() != rest.rows())
                throw InvalidInput("--scalar displacement: " + printable(a.inputs[k]) + " has " +
                                   std::to_string(x.rows()) + " vertices, " + printable(a.inputs.front()) +
                                   " has " + std::to_string(rest.rows()));
            const Eigen::VectorXd d = (x - rest).rowwise().norm();
            values[k].assign(d.data(), d.data() + d.size());
        }
        label = "moved";
    }
    else if (!a.scalar.empty())
        throw InvalidInput("--scalar " + quote(a.scalar) + ": expected quality or displacement");
    for (std::size_t k = 0; k < values.size(); ++k)
        if (std::any_of(values[k].begin(), values[k].end(), [](double v) { return !std::isfinite(v); }))
            throw InvalidInput(printable(a.inputs[k]) + ": a scalar value is not finite");
    return values;
}

void run(const RenderArguments& a)
{
    const Log log(a.quiet);
    if (!a.fields.empty() && !a.scalar.empty())
        throw InvalidInput("--field and --scalar: give one of them");
    Outputs outputs(a.inputs.front());
    outputs.add(a.output, "--output", false);
    if (std::filesystem::path(a.output).extension() != ".png")
        throw InvalidInput("--output " + quote(a.output) + ": the picture is written as PNG (.png)");
    for (const auto& input : a.inputs)
        if (std::filesystem::path(input).extension() == ".png")
            throw InvalidInput(printable(input) + ": is a picture, not a mesh");
    check_picture(a.picture, "--view/--size");
    const std::vector<std::string> titles = split_commas(a.titles);
    if (!a.titles.empty() && titles.size() != a.inputs.size())
        throw InvalidInput("--titles " + quote(a.titles) + ": " + std::to_string(titles.size()) +
                           " titles for " + std::to_string(a.inputs.size()) + " meshes");

    const auto start = Clock::now();
    std::vector<std::unique_ptr<MeshFile>> meshes;
    for (const auto& input : a.inputs)
        meshes.push_back(std::make_unique<MeshFile>(read_mesh(input)));
    Picture picture;
    picture.arguments = a.picture;
    const auto values = scalars(a, meshes, picture.label);
    for (std::size_t k = 0; k < meshes.size(); ++k)
    {
        PicturePanel panel;
        panel.mesh = &meshes[k]->mesh;
        panel.positions = positions(meshes[k]->mesh);
        panel.scalar = values[k];
        for (const auto& spec : a.highlight)
        {
            try
            {
                const VertexIndices v = select_vertices(spec, meshes[k]->mesh, meshes[k]->groups);
                panel.highlight.insert(panel.highlight.end(), v.begin(), v.end());
            }
            catch (const Error& e)
            {
                throw InvalidInput("--highlight: " + printable(a.inputs[k]) + ": " + e.what());
            }
        }
        panel.title = titles.empty() ? std::string() : titles[k];
        picture.panels.push_back(std::move(panel));
    }
    if (!values.front().empty())
    {
        picture.lo = values.front().front();
        picture.hi = picture.lo;
        for (const auto& v : values)
        {
            picture.lo = std::min(picture.lo, *std::min_element(v.begin(), v.end()));
            picture.hi = std::max(picture.hi, *std::max_element(v.begin(), v.end()));
        }
        if (!a.range.empty())
            std::tie(picture.lo, picture.hi) = parse_range(a.range);
        else if (!(picture.lo < picture.hi))
            picture.hi = picture.lo + 1.0;  // a constant field: its value at the bottom of the bar
        if (!a.label.empty())
            picture.label = a.label;
    }
    outputs.write(a.output, [&](const auto& to) { write_picture(to, picture); });
    outputs.commit();
    log.line("render   " + std::to_string(a.inputs.size()) + " mesh(es) in " +
             format_ms(milliseconds_since(start)) + " -> " + a.output);
}

}  // namespace

void add_render_command(CLI::App& app)
{
    auto args = std::make_shared<RenderArguments>();
    CLI::App* cmd = app.add_subcommand(
        "render", "Draw meshes side by side into a PNG picture (offscreen OpenGL, no display needed).");
    cmd->footer("Every mesh is framed by the same camera, so before and after compare. "
                "--field colours the meshes by a PLY file's quality (what lapdeform field and "
                "deform --field-out write) in viridis with a colour bar.\n"
                "Example: lapdeform render creature.obj raised.obj -o raised.png --view side "
                "--highlight group:head --titles before,after");
    cmd->add_option("meshes", args->inputs, "Meshes to draw, left to right (.obj, .off, .ply, .stl)")
        ->required();
    cmd->add_option("-o,--output", args->output, "Output picture (.png)")->required();
    cmd->add_option("--field", args->fields,
                    "Colour the meshes by a PLY file's vertex quality: one file for all, or one "
                    "per mesh (repeat the option)")
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    cmd->add_option("--scalar", args->scalar,
                    "quality (each PLY mesh's own) or displacement (distance each vertex moved "
                    "from the first mesh's)");
    cmd->add_option("--range", args->range, "LO,HI of the colour bar (default: the values' range)");
    cmd->add_option("--label", args->label, "The colour bar's label (default: strength, quality or moved)");
    cmd->add_option("--titles", args->titles, "Comma-separated panel titles, one per mesh");
    cmd->add_option("--view", args->picture.view, "front (from +z), side (from +x), top (from +y) or AZ,EL")
        ->capture_default_str();
    cmd->add_option("--size", args->picture.size, "W,H in pixels (default 400 x 400 per mesh)");
    cmd->add_flag("--wireframe", args->picture.wireframe, "Draw the edges");
    cmd->add_option("--highlight", args->highlight,
                    "Vertices to draw in orange, SEL as for deform (repeatable: the union)")
        ->expected(1)
        ->allow_extra_args(false)
        ->take_all();
    cmd->add_flag("-q,--quiet", args->quiet, "No progress line on stderr");
    cmd->callback([args] { run(*args); });
}

}  // namespace lapdeform::cli
