#pragma once
// What every editing command shares: the input mesh, the handle and fixed selections, the handle
// transform and the deformation options, as options on the command line and as a loaded edit.

#include <lapdeform/deformation.h>
#include <lapdeform/mesh_io.h>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace lapdeform::cli {

/// The command-line words of an edit, before they are checked.
struct EditArguments
{
    std::string input;
    std::vector<std::string> handle;
    std::vector<std::string> fixed;
    std::vector<std::string> region;
    std::string rotate;
    std::string pivot = "origin";
    std::string translate;
    std::string preset;
    std::string weights, normalization, degenerate, distance, falloff, interp, solver, ordering;
    std::string constraints;
    std::string method, graph_energy;
    VolumetricGraphOptions graph;
    double graph_weight = 3.0;
    std::string non_manifold = "split";
    bool clamp = false;
    double handle_weight = 1.0;
    double fixed_weight = 1.0;
    int rotation_iterations = 0;
    double rotation_tolerance = 0.0;
    bool preserve_volume = false;
    bool quiet = false;
};

/// Which option groups a command takes.
struct EditOptionSet
{
    bool transform = true;  ///< --rotate, --pivot, --translate
    bool weights = true;    ///< --weights, --normalization, --clamp, --degenerate
    bool solve = true;      ///< --interp, --solver, --ordering, --constraints, --roi,
                            ///< --handle-weight, --fixed-weight, --rotation-iterations,
                            ///< --rotation-tolerance, --preserve-volume, --preset, --method and
                            ///< the volumetric graph's options
};

/// Adds the input positional and the edit options to `command`.
void add_edit_options(CLI::App& command, EditArguments& arguments, const EditOptionSet& set = {});

/// The deformation options an edit asks for: the defaults or `--preset report`, then every option
/// given explicitly. `--weights`, `--interp` and `--method` are read only when they name one
/// value (compare takes lists of them).
/// \throw InvalidInput naming the option on a bad value.
DeformationOptions deformation_options(const EditArguments& arguments, const CLI::App& command);

/// Progress lines on stderr, one per phase; `--quiet` silences all but warnings.
class Log
{
  public:
    explicit Log(bool quiet) : quiet_(quiet) {}

    void line(const std::string& text) const;
    static void warning(const std::string& text);

  private:
    bool quiet_;
};

/// A loaded, checked edit.
struct Edit
{
    MeshFile file;
    VertexIndices handle;
    VertexIndices fixed;
    VertexIndices region;  ///< empty: the whole mesh may move
    HandleTransform transform;
    double load_ms = 0.0;
};

/// Parses the transform, loads the mesh, resolves the selections (each the union of its
/// `--handle` / `--fixed` words) and checks they do not overlap. Prints the load line and the
/// reader's notes only once everything is checked, so that a refused edit prints one line.
/// \throw InvalidInput or IoError naming the option or file.
Edit load_edit(const EditArguments& arguments, const Log& log);

/// A session on the edit's mesh (for vgl its graph built).
/// \throw InvalidInput naming `--method vgl` and the input file when the graph refuses the mesh.
Deformer new_session(const EditArguments& arguments, const Edit& edit, const DeformationOptions& options);

}  // namespace lapdeform::cli
