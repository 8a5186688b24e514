#pragma once
// What every editing command shares: the input mesh, the handle and fixed selections, the handle
// transform and the deformation options, as options on the command line and as a loaded edit.

#include "output.h"
#include "progress_log.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace lapdeform::cli {

/// The command-line words of an edit, before they are checked: the edit's own (input,
/// selections, transform) and the option table's, as given.
struct EditArguments
{
    std::string input;
    std::vector<std::string> handle;
    std::vector<std::string> fixed;
    std::vector<std::string> region;
    std::string sel;  ///< `--sel FILE`: handle, fixed set and region from one `.sel` file
    std::string rotate;
    std::string pivot = "origin";
    std::string translate;
    std::string non_manifold = "split";
    bool quiet = false;
    std::string command;  ///< the subcommand's name ("deform"), set by `add_edit_options`
    std::map<std::string, std::string, std::less<>> given;  ///< the table's options given on the
                                                            ///< command line: key → text

    /// The text given for the table's option `key` ("weights", "preset"), or "".
    std::string text(std::string_view key) const;
};

/// Adds the input positional, the edit's selections (`--handle`, required but for `view`;
/// `--fixed`; `--roi` but for `field` and `view`; `--sel`, which excludes the other three, but
/// for `curve` and `view`), the transform (but for `field` and `curve`) and the option table's
/// options that `command` takes.
void add_edit_options(CLI::App& command, EditArguments& arguments);

/// The deformation options an edit asks for: the defaults or `--preset report`, then every option
/// given explicitly, checked by `lapdeform::validate`. `--weights`, `--interp` and `--method` are
/// read only when they name one value, and only compare takes lists of them (and reads them).
/// \throw InvalidInput naming the option on a bad value.
DeformationOptions deformation_options(const EditArguments& arguments);

/// The message of a refused option, with the driver's flag for the field: "FLAG: CONTEXTREASON".
InvalidInput option_error(const InvalidOption& error, const std::string& context = "");

/// A loaded, checked edit.
struct Edit
{
    MeshFile file;
    VertexIndices handle;
    VertexIndices fixed;
    VertexIndices region;  ///< empty: the whole mesh may move
    HandleTransform transform;
    options::Rotation rotation;               ///< `--rotate` as given (none: 0°)
    Vec3 translation = Vec3::Zero();          ///< `--translate` as given
    double load_ms = 0.0;
};

/// Parses the transform, loads the mesh, checks what the options ask of it (`--preserve-volume`
/// a closed mesh), resolves the selections (each the union of its `--handle` / `--fixed` words,
/// or the roles of `--sel`'s file: 2 handle, 0 fixed, 1 and 2 the region) and checks they do not
/// overlap. Prints the load line and the
/// reader's notes only once everything is checked, so that a refused edit prints one line.
/// \throw InvalidInput or IoError naming the option or file.
Edit load_edit(const EditArguments& arguments, const Log& log);

/// Runs `command`, naming `input` in the SolverError it throws (the library says what failed,
/// the driver on which mesh): "INPUT: REASON".
void naming_input(const std::string& input, const std::function<void()>& command);

/// A session on the edit's mesh (for vgl its graph built), telling `progress` of its phases.
/// \throw InvalidInput naming `--method vgl` and the input file when the graph refuses the mesh.
Deformer new_session(const EditArguments& arguments, const Edit& edit, const DeformationOptions& options,
                     ProgressSink* progress = nullptr);

/// Adds an editing command's files to `outputs`, before any work: the meshes of `output`'s
/// `frame_paths` (under `--output`), then the JSON report `report` (`--report`) if it is given.
/// \return the frame paths, in pose order
/// \throw InvalidInput as `Outputs::add`
std::vector<std::filesystem::path> add_frames(Outputs& outputs, const std::string& output, int frames,
                                              const std::string& report);

/// Stages frame `path`: `result` (the edit's mesh, which every frame reuses) with its vertices
/// moved to `x` (#V × 3), in the input's format with its attributes (`source`).
/// \throw IoError naming `path`
void write_frame(Outputs& outputs, const std::filesystem::path& path, Mesh& result,
                 const Positions& x, const MeshFile& source);

/// Commits `outputs` and, when a report was written, prints its line.
/// \throw IoError as `Outputs::commit`
void commit(Outputs& outputs, const std::string& report, const Log& log);

}  // namespace lapdeform::cli
