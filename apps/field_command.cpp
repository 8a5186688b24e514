// `lapdeform field`: the strength field of a handle as PLY vertex colours and quality.

#include "commands.h"
#include "edit.h"
#include "output.h"

#include <lapdeform/colormap.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/names.h>
#include <lapdeform/strength_field.h>

#include <memory>

namespace lapdeform::cli {

void write_field(const std::filesystem::path& path, const Mesh& mesh, const StrengthField& field)
{
    VertexField data;
    data.quality = field.strength;
    data.color = viridis(field.strength, 0.0, 1.0);
    write_mesh_with_field(path, mesh, data);
}

namespace {

struct FieldArguments
{
    EditArguments edit;
    std::string output;
};

void run(const FieldArguments& a)
{
    const Log log(a.edit.quiet);
    const DeformationOptions options = deformation_options(a.edit);
    Outputs outputs(a.edit.input);
    outputs.add(a.output, "--output", true);
    if (!has_mesh_extension(a.output) || std::filesystem::path(a.output).extension() != ".ply")
        throw InvalidInput("--output " + quote(a.output) + ": the field is written as PLY (.ply)");
    const Edit edit = load_edit(a.edit, log);
    const auto start = Clock::now();
    const StrengthField field = strength_field(edit.file.mesh, edit.handle, options.strength, edit.fixed);
    log.line("field    " + std::string(to_string(options.strength.distance)) + ", max distance " +
             std::to_string(field.max_distance) + ", in " + format_ms(milliseconds_since(start)));
    if (field.unreachable > 0)
        log.warning(std::to_string(field.unreachable) +
                    " vertices cannot be reached from the handle: strength 0 there");
    outputs.write(a.output, [&](const auto& to) { write_field(to, edit.file.mesh, field); });
    outputs.commit();
    log.line("write    " + a.output + " (quality = strength; viridis colours, 0 purple to 1 yellow)");
}

}  // namespace

void add_field_command(CLI::App& app)
{
    auto args = std::make_shared<FieldArguments>();
    CLI::App* cmd = app.add_subcommand(
        "field", "Write a handle's strength field as PLY vertex colours and quality (for MeshLab).");
    add_edit_options(*cmd, args->edit);
    cmd->add_option("-o,--output", args->output, "Output PLY file")->required();
    cmd->callback([args] { run(*args); });
}

}  // namespace lapdeform::cli
