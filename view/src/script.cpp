#include <lapdeform/view/script.h>

#include <lapdeform/options/option_table.h>

#include <lapdeform/errors.h>
#include <lapdeform/options/names.h>

#include <cmath>
#include <filesystem>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>

namespace lapdeform::view {

using options::parse_enum;
using options::parse_falloff;
using options::parse_number;
using options::parse_rotation;
using options::parse_vec3;
using options::Rotation;

namespace {

// A whole number in [lo, hi], or the reason it is not.
int whole_number(const std::string& command, const std::string& text, int lo, int hi)
{
    const double n = parse_number(command, text);
    if (n != std::floor(n) || n < lo || n > hi)
        throw InvalidInput(command + " " + quote(text) + ": expected a whole number in [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(n);
}

// "X Y X Y ...": at least two points of two numbers each.
Polyline parse_points(const std::string& command, const std::string& value)
{
    std::istringstream words(value);
    std::vector<double> numbers;
    for (std::string w; words >> w;)
        numbers.push_back(parse_number(command, w));
    if (numbers.size() < 4 || numbers.size() % 2 != 0)
        throw InvalidInput(command + " " + quote(value) + ": expected X Y X Y ... (at least 2 points)");
    Polyline points(static_cast<Eigen::Index>(numbers.size() / 2), 2);
    for (std::size_t k = 0; k < numbers.size(); ++k)
        points(static_cast<Eigen::Index>(k / 2), static_cast<Eigen::Index>(k % 2)) = numbers[k];
    return points;
}

ScriptCommand parse_command(const std::string& word, const std::string& value)
{
    using namespace script;
    const auto no_value = [&](ScriptCommand command) {
        if (!value.empty())
            throw InvalidInput(word + " takes no value, not " + quote(value));
        return command;
    };
    if (word == "rotate")
    {
        const Rotation r = parse_rotation("rotate", value);
        return SetRotation{r.axis, r.degrees};
    }
    if (word == "translate")
        return SetTranslation{parse_vec3("translate", value)};
    if (word == "pivot")
    {
        if (value != "origin" && value != "centroid")
            parse_vec3("pivot", value);
        return SetPivot{value};
    }
    if (word == "handle" || word == "fixed")
    {
        if (value.empty())
            throw InvalidInput(word + ": expected a selection or none");
        std::vector<std::string> selection;
        if (value != "none")
            selection.push_back(value);
        return word == "handle" ? ScriptCommand(SetHandle{selection}) : ScriptCommand(SetFixed{selection});
    }
    if (word == "weights")
        return SetWeights{parse_enum<Weighting>("weights", value)};
    if (word == "distance")
        return SetDistance{parse_enum<DistanceKind>("distance", value)};
    if (word == "falloff")
        return SetFalloff{parse_falloff("falloff", value)};
    if (word == "interp")
        return SetInterp{parse_enum<Interpolation>("interp", value)};
    if (word == "refine")
    {
        // "refine N [TOLERANCE]": the tolerance is 0 (every iteration) unless given.
        std::istringstream words(value);
        std::string iterations, tolerance, extra;
        words >> iterations >> tolerance >> extra;
        if (!extra.empty())
            throw InvalidInput("refine " + quote(value) + ": expected N [TOLERANCE]");
        const double t = tolerance.empty() ? 0.0 : parse_number("refine", tolerance);
        if (t < 0.0)
            throw InvalidInput("refine " + quote(value) + ": the tolerance must be ≥ 0");
        return SetRefinement{whole_number("refine", iterations, 0, kMaxRefinements), t};
    }
    if (word == "field")
    {
        if (value != "on" && value != "off")
            throw InvalidInput("field " + quote(value) + ": expected on or off");
        return SetField{value == "on"};
    }
    if (word == "view")
        return SetView{parse_view(value)};
    if (word == "stroke")
        return value == "none" ? ScriptCommand(ClearCurve{}) : ScriptCommand(PickCurve{parse_points("stroke", value)});
    if (word == "curve-shape")
        return SetCurveShape{parse_points("curve-shape", value)};
    if (word == "curve-target")
    {
        std::istringstream words(value);
        std::string index, x, y, extra;
        words >> index >> x >> y >> extra;
        if (y.empty() || !extra.empty())
            throw InvalidInput("curve-target " + quote(value) + ": expected I X Y");
        return SetCurveTarget{whole_number("curve-target", index, 0, std::numeric_limits<int>::max()),
                              {parse_number("curve-target", x), parse_number("curve-target", y)}};
    }
    if (word == "curve-reach")
    {
        const double reach = parse_number("curve-reach", value);
        if (reach < 0.0 || reach > 1.0)
            throw InvalidInput("curve-reach " + quote(value) +
                               ": expected a share of the curve's length in [0, 1]");
        return SetReach{reach};
    }
    if (word == "stroke-pick")
    {
        std::istringstream words(value);
        std::string pick, radius, extra;
        words >> pick >> radius >> extra;
        const std::optional<StrokePick> kind = from_string<StrokePick>(pick);
        if (!kind || !extra.empty())
            throw InvalidInput("stroke-pick " + quote(value) + ": expected " + names_of<StrokePick>() +
                               ", then a radius");
        StrokeOptions o;
        o.pick = *kind;
        o.radius = radius.empty() ? 0.0 : parse_number("stroke-pick", radius);
        if (o.radius < 0.0)
            throw InvalidInput("stroke-pick " + quote(value) + ": the radius must be ≥ 0 (0: the default)");
        return SetStrokePick{o};
    }
    if (word == "save")
    {
        if (value.empty())
            throw InvalidInput("save: expected a file name");
        return Save{value};
    }
    if (word == "print")
        return no_value(Print{});
    if (word == "screenshot")
    {
        if (std::filesystem::path(value).extension() != ".png")
            throw InvalidInput("screenshot " + quote(value) + ": the screenshot is written as PNG (.png)");
        return Screenshot{value};
    }
    if (word == "fps")
        return MeasureFps{whole_number("fps", value, 1, kMaxFpsFrames)};
    if (word == "quit")
        return no_value(Quit{});
    throw InvalidInput("unknown command " + quote(word));
}

std::string where(const std::string& file, int line)
{
    return file + " line " + std::to_string(line) + ": ";
}

}  // namespace

Script parse_script(std::istream& text, const std::string& file)
{
    Script script;
    script.file = file;
    int number = 0;
    for (std::string line; std::getline(text, line);)
    {
        ++number;
        std::istringstream in(line);
        std::string word, value;
        in >> word;
        std::getline(in >> std::ws, value);
        value.erase(value.find_last_not_of(" \t\r") + 1);  // a script saved with CRLF endings
        if (word.empty() || word[0] == '#')
            continue;
        try
        {
            script.lines.push_back({number, parse_command(word, value)});
        }
        catch (const Error& e)
        {
            throw InvalidInput(where(file, number) + e.what());
        }
    }
    return script;
}

WindowRequest run_line(Model& model, const Script& script, const ScriptLine& line, std::ostream& out)
{
    using namespace script;
    WindowRequest request;
    DeformationOptions options = model.session().options;
    struct Apply
    {
        Model& model;
        DeformationOptions& options;
        WindowRequest& request;
        std::ostream& out;

        void operator()(const SetRotation& c) { model.set_rotation(c.axis, c.degrees); }
        void operator()(const SetTranslation& c) { model.set_translation(c.translation); }
        void operator()(const SetPivot& c) { model.set_pivot(c.pivot); }
        void operator()(const SetHandle& c) { model.set_handle(c.handle); }
        void operator()(const SetFixed& c) { model.set_fixed(c.fixed); }
        void operator()(const SetWeights& c)
        {
            options.laplacian.weighting = c.weighting;
            model.set_options(options);
        }
        void operator()(const SetDistance& c)
        {
            options.strength.distance = c.distance;
            model.set_options(options);
        }
        void operator()(const SetFalloff& c)
        {
            options.strength.falloff = c.falloff;
            model.set_options(options);
        }
        void operator()(const SetInterp& c)
        {
            options.interpolation = c.interpolation;
            model.set_options(options);
        }
        void operator()(const SetRefinement& c) { model.set_refinement(c.iterations, c.tolerance); }
        void operator()(const SetField& c) { model.set_show_field(c.show); }
        void operator()(const SetView& c) { model.set_view(c.view); }
        void operator()(const PickCurve& c) { model.pick_curve(c.stroke); }
        void operator()(const ClearCurve&) { model.clear_curve(); }
        void operator()(const SetStrokePick& c) { model.set_stroke(c.stroke); }
        void operator()(const SetCurveTarget& c) { model.set_curve_target(c.index, c.target); }
        void operator()(const SetCurveShape& c) { model.set_curve_shape(c.shape); }
        void operator()(const SetReach& c) { model.set_reach(c.reach); }
        void operator()(const Save& c) { model.save(c.path); }
        void operator()(const Print&) { out << model.command_line("OUTPUT.obj") << '\n'; }
        void operator()(const Screenshot& c) { request.screenshot = c.path; }
        void operator()(const MeasureFps& c) { request.fps_frames = c.frames; }
        void operator()(const Quit&) { request.quit = true; }
    };
    try
    {
        std::visit(Apply{model, options, request, out}, line.command);
    }
    catch (const Error& e)
    {
        throw InvalidInput(where(script.file, line.number) + e.what());
    }
    if (!model.ok())
        throw InvalidInput(where(script.file, line.number) + model.status());
    return request;
}

}  // namespace lapdeform::view
