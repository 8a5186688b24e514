#pragma once
/// \file option_table.h
/// The driver's options that set `DeformationOptions` (its `LaplacianOptions`,
/// `StrengthOptions` and `VolumetricGraphOptions` included), declared once. Each `OptionSpec`
/// gives an option's flag, its key (the JSON report's, and the keyword a binding or a batch
/// manifest takes), its help, its values, the subcommands that take it, how a textual value
/// sets it and how its current value is spelled. The command-line parser, the JSON report's
/// `options`, the command line that reproduces a session, `--help` and the README's option table
/// are all made from this table; adding an option is one entry here and the code that uses it.
///
/// Values are only parsed here; whether they are in range is for the library to say
/// (`lapdeform::validate`); a test holds the table's documented ranges to the library's.

#include "names.h"

#include <lapdeform/curve.h>
#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>

#include <functional>
#include <map>

#include <string>
#include <string_view>
#include <vector>

namespace lapdeform::options {

/// The driver's subcommands, as bits: `OptionSpec::commands` says which take an option.
enum Command : unsigned
{
    kDeform = 1u << 0,
    kCompare = 1u << 1,
    kBench = 1u << 2,
    kView = 1u << 3,
    kField = 1u << 4,
    kGraph = 1u << 5,
    kCurve = 1u << 6,
};

/// The bit of the subcommand called `name` ("deform", …); 0 for any other.
unsigned command_bit(std::string_view name);

/// What an option's value is.
enum class ValueKind
{
    Switch,   ///< a flag without a value: given means on
    Choice,   ///< one of `OptionSpec::choices`
    Falloff,  ///< a falloff kind, the sigmoid optionally with its constants (`sigmoid:56,12`)
    Real,     ///< a finite number
    Integer,  ///< a whole number
};

/// One option of the table.
struct OptionSpec
{
    std::string_view flag;        ///< "--handle-weight"
    std::string_view key;         ///< "handle_weight": JSON key and keyword
    std::string_view field;       ///< the member of `DeformationOptions` it sets, as
                                  ///< `InvalidOption::field()` names it ("handle_weight",
                                  ///< "laplacian.weighting", "graph.lattice_spacing"); empty
                                  ///< for `--preset`, which sets them all
    std::string_view value_name;  ///< "W" in `--handle-weight W`; empty for a switch
    std::string_view help;        ///< one line, for `--help` and the README
    ValueKind kind = ValueKind::Real;
    std::vector<EnumName> choices;  ///< the values of a `Choice` or `Falloff`
    double min = 0.0;               ///< numeric range [min, max] (open at min when
    double max = 0.0;               ///< `min_open`); min = max = 0: no range
    bool min_open = false;
    unsigned commands = 0;          ///< `Command` bits of the subcommands that take it
    unsigned lists = 0;             ///< subcommands that take a comma-separated list of values
                                    ///< (and read them themselves: `deformation_options` skips it)
    std::string_view group;         ///< `--help` group; empty for the command's own options
    /// Sets the option from `text`, `flag` naming it in errors.
    /// \throw InvalidInput "FLAG 'TEXT': …" when `text` does not parse
    std::function<void(DeformationOptions&, std::string_view flag, std::string_view text)> apply;
    /// The option's current value as `apply` takes it back; empty for `--preset`.
    std::function<std::string(const DeformationOptions&)> print;
    /// Whether the command line that reproduces a session spells the option.
    std::function<bool(const DeformationOptions&)> spelled;

    /// Sets the option from `text` (`apply`); whether the value is in range is `validate`'s to say.
    /// \throw InvalidInput naming the flag and the value when it does not parse
    /// `name` names the option in errors (default: the flag; a binding passes the key).
    void set(DeformationOptions& options, std::string_view text, std::string_view name = {}) const;
    /// `print` of a default-constructed `DeformationOptions` ("" for `--preset`).
    std::string default_text() const;
    /// "[1e-08, 1e+08]", "(0, ∞)", or "" without a range.
    std::string range_text() const;
};

/// Every option, in the order the help, the report and `option_flags` list them; `--preset`
/// first (it is applied before every other option).
const std::vector<OptionSpec>& option_table();

/// The entry with this flag ("--weights"), key ("weights") or field ("laplacian.weighting");
/// nullptr when none has it.
const OptionSpec* find_flag(std::string_view flag);
const OptionSpec* find_key(std::string_view key);
const OptionSpec* find_field(std::string_view field);

/// How a refusal names an option: by its flag ("--handle-weight"), as the driver takes it, or by
/// its key ("handle_weight"), as the Python module and a batch manifest take it.
enum class Naming
{
    Flag,
    Key,
};

/// The options of an edit: the defaults, then `--preset` when `given` has it, then every other
/// option of `given` in the table's order, checked by `lapdeform::validate`.
/// \param given    key → text, each value as the driver spells it ("cotan", "1e-3", "true")
/// \param command  the subcommand reading them ("deform", …; "" for a front end that is none):
///                 a comma list of an option whose `lists` holds its bit is left for it to read,
///                 and only `view` may set `rotation_tolerance` without `rotation_iterations`
/// \throw InvalidInput naming the option (as `naming` says) and its value: an unknown key (with
///        the closest known one), a value that does not parse, a list the command does not
///        take, a tolerance without iterations, or what `validate` refuses.
DeformationOptions options_from(const std::map<std::string, std::string, std::less<>>& given,
                                std::string_view command, Naming naming);

/// \return `spec`'s flag or key, as `naming` says.
std::string name_of(const OptionSpec& spec, Naming naming);

/// The message of a refused option, with the option's name for the field: "NAME: CONTEXTREASON".
InvalidInput option_error(const InvalidOption& error, Naming naming, const std::string& context = "");

/// A session of `options` on `mesh`, read from `input`, whose refusals name the option as
/// `naming` spells it: "NAME: INPUT: REASON" for an option the library refuses, "--method vgl:
/// INPUT: REASON" (or "method vgl: …") when the mesh cannot carry the volumetric graph.
/// \param progress as `Deformer`'s
/// \throw InvalidInput as described; what the `Deformer` constructor throws otherwise.
Deformer open_session(const Mesh& mesh, const DeformationOptions& options, const std::string& input,
                      Naming naming, ProgressSink* progress = nullptr);

/// The options as the flags that reproduce them, "--weights cotan --normalization row …": every
/// entry whose `spelled` says so, in the table's order.
std::string option_flags(const DeformationOptions& options);

/// The table as the README's Markdown option table: a header and one row per entry.
std::string markdown_table();

/// A finite number spelled by the whole of `text`.
/// \throw InvalidInput "OPTION 'TEXT': …"
double parse_number(std::string_view option, std::string_view text);

/// The enum value named `text` (see names.h).
/// \throw InvalidInput "OPTION 'TEXT': expected a|b|c"
template <class Enum>
Enum parse_enum(std::string_view option, std::string_view text)
{
    if (const auto value = from_string<Enum>(text))
        return *value;
    throw InvalidInput(std::string(option) + " " + quote(text) + ": expected " + names_of<Enum>());
}

/// "X,Y,Z" → vector.
/// \throw InvalidInput "OPTION 'TEXT': …" unless `text` is three finite comma-separated numbers
Vec3 parse_vec3(std::string_view option, std::string_view text);

/// A rotation axis (not necessarily unit) and angle, as `--rotate` takes them.
struct Rotation
{
    Vec3 axis = Vec3::UnitX();
    double degrees = 0.0;  ///< right-hand rule about `axis`
};

/// "x:15", "y:-30" or "AX,AY,AZ:DEG".
/// \throw InvalidInput "OPTION 'TEXT': …" naming what is wrong: no colon, an axis that is neither
///        x, y, z nor three numbers, a zero axis, an angle that is not a finite number
Rotation parse_rotation(std::string_view option, std::string_view text);

/// Where a rotation turns, as `--pivot` spells it: `origin`, `centroid` (of the handle's rest
/// positions) or `X,Y,Z`.
struct Pivot
{
    bool centroid = false;
    Vec3 point = Vec3::Zero();  ///< the pivot unless `centroid`

    /// \return the pivot of `handle` over the rest positions `P` (#V × 3); the centroid of an
    ///         empty handle is the origin.
    Vec3 at(const Positions& P, const VertexIndices& handle) const;
};

/// \throw InvalidInput "OPTION 'TEXT': …" unless `text` is origin, centroid or three numbers.
Pivot parse_pivot(std::string_view option, std::string_view text);

/// "; did you mean 'CANDIDATE'?" for the candidate closest to `word` by edit distance (at most
/// two edits, and fewer than half of `word`'s characters), or "" when none is that close.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

/// "linear", "sigmoid", "sigmoid:A,B", "smoothstep", "none".
/// \throw InvalidInput naming `option` for another text
Falloff parse_falloff(std::string_view option, std::string_view text);

/// A curve edit's scaling of its local transforms: "on", "off" or "clamped:MIN,MAX" with
/// 0 < MIN ≤ MAX (the curve command's `--scale`, Python's `scale=`).
/// \throw InvalidInput naming `option` for another text
CurveTransformOptions parse_curve_scale(std::string_view option, std::string_view text);

/// "sigmoid:56,12" for the sigmoid, the kind's name otherwise.
std::string falloff_name(const Falloff& falloff);

/// A double as the shortest text that reads back to it ("0.1", "1e-08").
std::string format_exact(double value);

/// A double with six significant digits ("%.6g"), for messages and tables.
std::string format_number(double value);

}  // namespace lapdeform::options
