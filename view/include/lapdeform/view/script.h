#pragma once
// The viewer's script language: one command a line, parsed before the window opens and run one
// a frame over the model. `lapdeform view --help` lists the commands.

#include <lapdeform/view/model.h>

#include <lapdeform/curve.h>
#include <lapdeform/strength_field.h>

#include <iosfwd>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace lapdeform::view {

/// The commands, each with its parsed value.
namespace script {
struct SetRotation { Vec3 axis; double degrees; };       ///< rotate AXIS:DEG
struct SetTranslation { Vec3 translation; };             ///< translate DX,DY,DZ
struct SetPivot { std::string pivot; };                  ///< pivot origin|centroid|X,Y,Z
struct SetHandle { std::vector<std::string> handle; };   ///< handle SEL|none (none: empty)
struct SetFixed { std::vector<std::string> fixed; };     ///< fixed SEL|none
struct SetWeights { Weighting weighting; };              ///< weights W
struct SetDistance { DistanceKind distance; };           ///< distance D
struct SetFalloff { Falloff falloff; };                  ///< falloff F
struct SetInterp { Interpolation interpolation; };       ///< interp I
struct SetRefinement { int iterations; double tolerance; };  ///< refine N [TOLERANCE] (default 0)
struct SetField { bool show; };                          ///< field on|off
struct SetView { View view; };                           ///< view front|side|top|AZ,EL
struct PickCurve { Polyline stroke; };                   ///< stroke X Y X Y ... (k ≥ 2 points)
struct ClearCurve {};                                    ///< stroke none
struct SetStrokePick { StrokeOptions stroke; };          ///< stroke-pick thin|band [RADIUS]
struct SetCurveTarget { int index; Eigen::Vector2d target; };  ///< curve-target I X Y
struct SetCurveShape { Polyline shape; };                ///< curve-shape X Y X Y ... (k ≥ 2)
struct SetReach { double reach; };                       ///< curve-reach R (R in [0, 1])
struct Save { std::string path; };                       ///< save FILE (any mesh format)
struct Print {};                                         ///< print: the driver command line
struct Screenshot { std::string path; };                 ///< screenshot FILE.png
struct MeasureFps { int frames; };                       ///< fps N: N frames, each a new pose
struct Quit {};                                          ///< quit
}  // namespace script

using ScriptCommand =
    std::variant<script::SetRotation, script::SetTranslation, script::SetPivot, script::SetHandle,
                 script::SetFixed, script::SetWeights, script::SetDistance, script::SetFalloff,
                 script::SetInterp, script::SetRefinement, script::SetField, script::SetView,
                 script::PickCurve, script::ClearCurve, script::SetStrokePick,
                 script::SetCurveTarget, script::SetCurveShape, script::SetReach, script::Save,
                 script::Print,
                 script::Screenshot, script::MeasureFps, script::Quit>;

/// The largest frame count `fps` takes.
constexpr int kMaxFpsFrames = 1000000;

/// One command and the line it was on (from 1).
struct ScriptLine
{
    int number = 0;
    ScriptCommand command;
};

/// A parsed script: its commands in order, blank lines and `#` comments left out.
struct Script
{
    std::string file;  ///< named in errors
    std::vector<ScriptLine> lines;
};

/// Parses the text of a script.
/// \throw InvalidInput "FILE line N: …" on the first line that is not a command with a valid
///        value: an unknown command, a value that does not parse, `fps` below 1, `field` other
///        than on/off, a screenshot not named .png, a value given to `print` or `quit`, a
///        stroke or shape of fewer than 2 points or an odd count of numbers, a curve-target
///        index that is not a whole number ≥ 0.
Script parse_script(std::istream& text, const std::string& file);

/// What a line asks of the window after it ran.
struct WindowRequest
{
    std::optional<std::string> screenshot;  ///< write the window to this PNG
    int fps_frames = 0;                     ///< measure this many frames (0: none)
    bool quit = false;
};

/// Runs `line` on `model`; `print` writes the command line (output OUTPUT.obj) to `out`.
/// \throw InvalidInput "FILE line N: …" when the model refuses the line (see `Model::ok`).
WindowRequest run_line(Model& model, const Script& script, const ScriptLine& line, std::ostream& out);

}  // namespace lapdeform::view
