// `lapdeform check`: read a mesh and say what validation finds, before anyone solves on it.

#include "arguments.h"
#include "commands.h"
#include "output.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/names.h>
#include <lapdeform/report/mesh_check.h>
#include <lapdeform/validation.h>

#include <iostream>
#include <memory>
#include <string>

namespace lapdeform::cli {

namespace {

// The exit status when the mesh was read but deform would refuse it (1 is "cannot be read", as
// for every command; 2 a usage error; 3 an internal error).
constexpr int kNotDeformable = 4;

struct CheckArguments
{
    std::string input;
    bool json = false;
    bool strict = false;
    std::string degenerate = "skip";
    std::string non_manifold = "split";
    std::size_t examples = 5;
};

void run(const CheckArguments& a)
{
    ReadOptions read;
    read.non_manifold = a.non_manifold == "refuse" ? NonManifoldPolicy::Refuse : NonManifoldPolicy::Split;
    ValidationOptions options;
    options.degenerate = parse_enum<DegenerateTriangles>("--degenerate", a.degenerate);
    options.max_examples = a.examples;

    const MeshFile file = read_mesh(a.input, read);  // an unreadable file throws: exit 1
    const MeshReport found = validate_mesh(file, options);
    const report::CheckOptions check{a.strict};
    std::cout << (a.json ? format_json(report::check_json(a.input, file, found, check))
                         : report::check_text(a.input, file, found, check));
    std::cout.flush();
    if (report::check_fails(found, check))
        throw ExitStatus{kNotDeformable};
}

}  // namespace

void add_check_command(CLI::App& app)
{
    auto args = std::make_shared<CheckArguments>();
    CLI::App* cmd = app.add_subcommand(
        "check", "Validate a mesh: degenerate triangles, duplicates, isolated and non-manifold "
                 "vertices, orientation, components, boundaries.");
    cmd->footer("Exit status: 0 when the mesh can be deformed (warnings and notes are printed), "
                "1 when it cannot be read (one line on stderr, as deform says it), 2 on a usage "
                "error, 4 when it was read but deform refuses it (an error finding, or with "
                "--strict any warning).");
    cmd->add_option("input", args->input, "Input mesh (.obj, .off, .ply, .stl)")->required();
    cmd->add_flag("--json", args->json, "Print the findings as JSON on stdout");
    cmd->add_flag("--strict", args->strict, "Exit with 4 on warnings as well as on errors");
    cmd->add_option("--degenerate", args->degenerate,
                    names_of<DegenerateTriangles>() +
                        ": as deform's option; error makes degenerate triangles an error")
        ->capture_default_str();
    cmd->add_option("--non-manifold", args->non_manifold,
                    "split|refuse: as deform's option; refuse makes a non-manifold file unreadable")
        ->capture_default_str()
        ->check(CLI::IsMember({"split", "refuse"}));
    cmd->add_option("--examples", args->examples, "Examples listed per finding")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000));
    cmd->callback([args] { run(*args); });
}

}  // namespace lapdeform::cli
