#pragma once
/// \file
/// Batches of edits, from C++ without the driver: a manifest of edits in JSON Lines, grouped so
/// that the edits of one mesh with one constraint set and one set of options share one
/// factorisation (one task, many poses), run group by group with the driver's guarantees.
///
/// A manifest holds one edit per line, a JSON object
/// `{"input": PATH, "output": PATH, "options": {"handle": "group:head", "rotate": "x:15",
/// "weights": "cotan", …}}`: `options` takes the driver's long names without the dashes (the
/// keys of the option table and of the edit table: `handle`, `fixed`, `roi`, `rotate`, `pivot`,
/// `translate`, `frames`, `non_manifold`, `weights`, `handle_weight`, …) and their values as the
/// driver spells them (a string; a number or a boolean is spelled as the driver would; `handle`,
/// `fixed` and `roi` also take a list of selections, their union). An edit is what `lapdeform
/// deform INPUT -o OUTPUT --KEY VALUE …` does, and writes the same bytes. Relative paths resolve
/// against the manifest's folder. Blank lines are skipped; a UTF-8 byte-order mark is skipped.
///
/// This module sits above the library and beside the driver: it reads the option and edit
/// tables' spellings (lapdeform::options), which the library does not know.

#include <lapdeform/options/edit_table.h>
#include <lapdeform/options/option_table.h>

#include <lapdeform/deformation.h>

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace lapdeform::batch {

/// One edit of a manifest, read but not run.
struct EditRequest
{
    std::size_t index = 0;              ///< its place in the manifest's edits (0-based)
    std::size_t line = 0;               ///< its line in the manifest (1-based)
    std::string text;                   ///< the line as written (what `parse_edit` reads back)
    std::filesystem::path input;        ///< resolved against the manifest's folder
    std::filesystem::path output;       ///< likewise; with `frames` N > 1, the frame files'
                                        ///< pattern (`options::frame_paths`)
    options::EditTexts words;           ///< the edit table's words, as given
    std::map<std::string, std::string, std::less<>> given;  ///< the option table's, key → text
    options::EditWords edit;            ///< `words` parsed
    DeformationOptions options;         ///< `given` parsed and validated
    std::string group_key;              ///< equal for edits that share one factorisation
    std::string error;                  ///< why the edit is refused before it runs; empty if not
};

/// A manifest's edits, in its order.
struct Manifest
{
    std::filesystem::path folder;        ///< what relative paths resolve against
    std::vector<EditRequest> edits;     ///< one per non-blank line
};

/// Reads one manifest line (`text`, of line `line`) into a request. A line that cannot be an edit (not a JSON object, a missing or unknown key,
/// an option or word that does not parse or validate) is not thrown: it gives a request whose
/// `error` says why ("rotate 'q:15': …"), and relative paths in it (`input`, `output`, a `sel`
/// file, an `ids:FILE` selection) resolved against `folder`.
EditRequest parse_edit(std::string_view text, std::size_t line, const std::filesystem::path& folder);

/// Reads a manifest from `in`, each line through `parse_edit`. Also refuses (in `error`) an edit
/// whose output is an earlier edit's output, or any edit's input.
Manifest parse_manifest(std::istream& in, const std::filesystem::path& folder);

/// `parse_manifest` of the file at `path`, relative paths resolved against its folder.
/// \throw IoError naming `path` when it cannot be read.
Manifest read_manifest(const std::filesystem::path& path);

/// The manifest's edits that can run, in groups sharing a factorisation: indices into
/// `manifest.edits`, each group in manifest order, the groups in the order of their first edit.
/// Refused edits are in no group.
std::vector<std::vector<std::size_t>> group_edits(const Manifest& manifest);

/// A slice of a batch: the groups whose position k (in `group_edits`' order) has k mod `count`
/// = `index`. The slices of 0/N … N−1/N partition the groups, the same way on every machine.
struct Shard
{
    int index = 0;
    int count = 1;
};

/// "I/N" with 0 ≤ I < N.
/// \throw InvalidInput "OPTION 'TEXT': …" otherwise.
Shard parse_shard(std::string_view option, std::string_view text);

/// \return whether group position `k` is in `shard`.
bool in_shard(std::size_t k, const Shard& shard);

/// What became of one edit.
enum class Status
{
    Ok,       ///< every output written
    Error,    ///< refused or failed; `error` says why, the other edits went on
    Skipped,  ///< every output exists and is newer than the input: not run again
};

/// "ok", "error", "skipped".
std::string_view to_string(Status status);

/// The result of one edit.
struct EditResult
{
    std::size_t index = 0;                      ///< as `EditRequest::index`
    std::size_t line = 0;                       ///< as `EditRequest::line`
    Status status = Status::Error;
    std::filesystem::path input;
    std::filesystem::path output;
    std::vector<std::filesystem::path> frames;  ///< the files written (or that would be)
    std::string error;                          ///< one line, for `Status::Error`
    std::size_t group_size = 0;                 ///< edits of its group that ran (0 if none did)
    double load_ms = 0.0;                       ///< the group's mesh load (shared by its edits)
    double setup_ms = 0.0;                      ///< the group's factorisation (shared)
    double deform_ms = 0.0;                     ///< this edit's poses
    double write_ms = 0.0;                      ///< this edit's files
};

/// The result of a refused request (its `error`).
EditResult refused(const EditRequest& request);

/// Runs one group of `group_edits`: loads the mesh once, factors once for the group's constraint
/// set and options, then poses and writes each edit (every frame of it) with the library's
/// atomic writers, as `lapdeform deform` would. An edit whose outputs all exist and are newer
/// than its input is skipped (and a group of only such edits loads nothing); an edit whose
/// output is refused (the input itself, a directory, a missing folder, an unknown extension) or
/// whose solve or write fails is an error; a failure of the group's load or setup is every
/// remaining edit's error. Nothing is thrown for an edit's failure.
/// \pre every request shares one `group_key` and has no `error`
/// \return one result per request, in their order
std::vector<EditResult> run_group(const std::vector<EditRequest>& requests);

/// Runs the groups of `manifest` in `shard`, one after the other, calling `on_result` (if set)
/// as each edit ends. \return the results of the shard's edits (refused edits in shard 0 only),
/// in manifest order.
std::vector<EditResult> run_manifest(const Manifest& manifest, const Shard& shard = {},
                                     const std::function<void(const EditResult&)>& on_result = {});

/// A result as the report and the Python module give it: `line`, `input`, `output`, `status`,
/// `error` (for an error), `frames` (for N > 1), `group_size`, and `timings_ms` with `load`,
/// `setup` (the group's), `deform` and `write` (the edit's).
nlohmann::json to_json(const EditResult& result);

}  // namespace lapdeform::batch
