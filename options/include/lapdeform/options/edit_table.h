#pragma once
/// \file edit_table.h
/// The words of an edit besides its deformation options — the handle, fixed and region
/// selections, the handle's rotation, pivot and translation, the frames and the non-manifold
/// policy — declared once, as option_table.h declares the options. The driver's subcommands
/// register their flags from this table, a batch manifest's `options` and the Python module read
/// their keys through it, and `resolve_edit` places an edit on its mesh for all of them alike.

#include "option_table.h"

#include <lapdeform/mesh_io.h>
#include <lapdeform/transform.h>
#include <lapdeform/validation.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace lapdeform::options {

/// An edit's words, parsed (the selections are kept as their texts: they need the mesh).
struct EditWords
{
    std::vector<std::string> handle;  ///< selections (SEL); the handle is their union
    std::vector<std::string> fixed;   ///< selections of the fixed set; default none
    std::vector<std::string> roi;     ///< selections of the region of interest; default none (the
                                      ///< whole mesh may move)
    std::string sel;                  ///< a `.sel` file (one 0, 1 or 2 per vertex: fixed, free,
                                      ///< handle): the handle, the fixed set and the region at once
                                      ///< (2 handle, 0 fixed, 1 and 2 the region); default none
    Rotation rotate;                  ///< the handle's rotation; default 0° (none)
    Pivot pivot;                      ///< the rotation's centre; default the origin
    Vec3 translate = Vec3::Zero();    ///< the handle's translation after the rotation; default none
    int frames = 1;                   ///< poses from the identity to the full transform, in [1, 10000]
    NonManifoldPolicy non_manifold = NonManifoldPolicy::Split;  ///< default: split
};

/// One word of the edit table.
struct EditWordSpec
{
    std::string_view flag;        ///< "--handle"
    std::string_view key;         ///< "handle": a manifest's key and a binding's keyword
    std::string_view value_name;  ///< "SEL" in `--handle SEL`
    std::string_view help;        ///< one line, for `--help`
    unsigned commands = 0;        ///< `Command` bits of the subcommands that take it
    unsigned required = 0;        ///< `Command` bits of the subcommands that require it
    bool repeatable = false;      ///< each occurrence is one more value (a selection of the union)
    std::vector<std::string_view> replaces;  ///< keys of the words this one stands for: given with
                                             ///< any of them it is refused, and it meets their
                                             ///< requirement
    std::vector<std::string_view> choices;  ///< the values a choice takes; empty for free text
    bool default_shown = false;   ///< whether `--help` shows the default (not for "no rotation")
    /// Sets the word from `text` (appends it when `repeatable`), `name` naming it in errors.
    /// \throw InvalidInput "NAME 'TEXT': …" when `text` does not parse or is out of range
    std::function<void(EditWords&, std::string_view name, std::string_view text)> apply;
    /// The word's value as `apply` takes it back; "" for a repeatable word.
    std::function<std::string(const EditWords&)> print;

    /// `print` of a default-constructed `EditWords` when `default_shown`, "" otherwise.
    std::string default_text() const;
};

/// Every edit word, in the order `--help` lists them.
const std::vector<EditWordSpec>& edit_table();

/// The word with this key ("rotate") or flag ("--rotate"); nullptr when none has it.
const EditWordSpec* find_edit_key(std::string_view key);
const EditWordSpec* find_edit_flag(std::string_view flag);

/// The texts given for each edit word: key → one text per occurrence.
using EditTexts = std::map<std::string, std::vector<std::string>, std::less<>>;

/// The edit words of `given`, parsed; the others keep their defaults.
/// \param command  the subcommand reading them ("deform", …; "" for a front end that is none,
///                 which takes every word and requires none)
/// \throw InvalidInput naming the word (as `naming` says) and its text: an unknown key (with the
///        closest known one), a word `command` does not take, several texts of a word that takes
///        one, a text that does not parse, a word beside one it replaces (`--sel` beside
///        `--handle`), or no handle for a subcommand.
EditWords edit_words_from(const EditTexts& given, std::string_view command, Naming naming);

/// An edit placed on its mesh.
struct ResolvedEdit
{
    VertexIndices handle;  ///< sorted; empty only for a command that takes no handle (view, curve)
    VertexIndices fixed;   ///< sorted, disjoint from `handle`
    VertexIndices region;  ///< sorted; empty: the whole mesh may move
    HandleTransform transform;  ///< the rotation about the pivot (over the rest positions), then
                                ///< the translation
    MeshReport report;     ///< what `validate_mesh` found: warnings only (errors refuse)
};

/// Checks `file` as `lapdeform check` would (an error refuses it), checks what `options` ask of
/// it (`validate(options, mesh)`: a closed mesh for `preserve_volume`), resolves the selections
/// (each set the union of its selections, or the roles of the `sel` file) and places the
/// transform.
/// \param input  the file's name, for messages
/// \throw InvalidInput "INPUT: …" for a refused mesh or option, "NAME: …" for a selection or a
///        `.sel` file that fails, naming the handle and fixed words when they overlap.
ResolvedEdit resolve_edit(const EditWords& words, const MeshFile& file, const DeformationOptions& options,
                          const std::string& input, Naming naming);

/// The output files of an edit of `frames` poses: `output` itself for one; for N > 1,
/// "name_007.ext" with as many digits as N − 1 needs (at least three).
std::vector<std::filesystem::path> frame_paths(const std::filesystem::path& output, int frames);

/// `TooLargeError::suggestions()` as a front end's users spell them, each field through the
/// option or edit table: "; it shrinks with --constraints hard, --roi SEL, --graph-energy edges
/// or a smaller --shell-vertices N" (`Naming::Flag`) or "…constraints='hard', roi=SEL, …"
/// (`Naming::Key`); "" without suggestions.
std::string shrinking_text(const std::vector<OptionChange>& changes, Naming naming);

/// `error`'s problem followed by its suggestions, as `naming` spells them.
std::string too_large_message(const TooLargeError& error, Naming naming);

}  // namespace lapdeform::options
