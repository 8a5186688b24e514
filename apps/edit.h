#pragma once
// What every editing command shares: the input mesh, the handle and fixed selections, the handle
// transform and the deformation options, as options on the command line and as a loaded edit.

#include "output.h"
#include "progress_log.h"

#include <lapdeform/options/edit_table.h>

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

/// The command-line words of an edit, before they are checked: the input, the edit table's words
/// and the option table's options, as given.
struct EditArguments
{
    std::string input;
    bool quiet = false;
    std::string command;  ///< the subcommand's name ("deform"), set by `add_edit_options`
    options::EditTexts words;  ///< the edit table's words given: key → one text per occurrence
    std::map<std::string, std::string, std::less<>> given;  ///< the table's options given on the
                                                            ///< command line: key → text

    /// The text given for the table's option `key` ("weights", "preset"), or "".
    std::string text(std::string_view key) const;
    /// The edit words, parsed (`options::edit_words_from`).
    /// \throw InvalidInput naming the flag and its value when it does not parse.
    options::EditWords edit_words() const;
};

/// Adds the input positional, the edit table's words and the option table's options that
/// `command` takes.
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

/// Parses the edit words, loads the mesh and places the edit on it (`options::resolve_edit`:
/// the mesh checked, what the options ask of it, the selections or the roles of `--sel`'s file,
/// the transform). Prints the load line and the reader's notes only once everything is checked,
/// so that a refused edit prints one line.
/// \throw InvalidInput or IoError naming the option or file.
Edit load_edit(const EditArguments& arguments, const Log& log);

/// Runs `command`, naming `input` in the SolverError it throws (the library says what failed,
/// the driver on which mesh): "INPUT: REASON".
void naming_input(const std::string& input, const std::function<void()>& command);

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
