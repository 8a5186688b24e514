#include <lapdeform/options/option_table.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lapdeform::options {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The subcommands of an edit, and the groups of them that take an option (as the help lists
// them: `field` only computes the strength field, `graph` only builds the volumetric graph).
constexpr unsigned kEditing = kDeform | kCompare | kBench | kView | kCurve;
constexpr unsigned kStrength = kEditing | kField;
constexpr unsigned kGraphBuilding = kEditing | kGraph;

// What an entry says of itself; the builders below add its kind, values and accessors.
struct Head
{
    std::string_view flag;
    std::string_view key;
    std::string_view field;
    std::string_view value_name;
    std::string_view help;
    unsigned commands = 0;
    unsigned lists = 0;
};

OptionSpec from_head(const Head& h, ValueKind kind)
{
    OptionSpec s;
    s.flag = h.flag;
    s.key = h.key;
    s.field = h.field;
    s.value_name = h.value_name;
    s.help = h.help;
    s.kind = kind;
    s.commands = h.commands;
    s.lists = h.lists;
    s.spelled = [](const DeformationOptions&) { return true; };
    return s;
}

// `member` is a generic lambda `[](auto& o) -> auto& { return o.…; }`, so that one accessor
// serves both the setter and the printer.
template <class Enum, class Member>
OptionSpec choice(const Head& h, Member member)
{
    OptionSpec s = from_head(h, ValueKind::Choice);
    s.choices = enum_names<Enum>();
    s.apply = [member](DeformationOptions& o, std::string_view flag, std::string_view text) {
        member(o) = parse_enum<Enum>(flag, text);
    };
    s.print = [member](const DeformationOptions& o) { return std::string(to_string(member(o))); };
    return s;
}

template <class Member>
OptionSpec real(const Head& h, double min, double max, bool min_open, Member member)
{
    OptionSpec s = from_head(h, ValueKind::Real);
    s.min = min;
    s.max = max;
    s.min_open = min_open;
    s.apply = [member](DeformationOptions& o, std::string_view flag, std::string_view text) {
        member(o) = parse_number(flag, text);
    };
    s.print = [member](const DeformationOptions& o) { return format_exact(member(o)); };
    return s;
}

template <class Member>
OptionSpec integer(const Head& h, double min, double max, Member member)
{
    OptionSpec s = from_head(h, ValueKind::Integer);
    s.min = min;
    s.max = max;
    s.apply = [member](DeformationOptions& o, std::string_view flag, std::string_view text) {
        int value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || error != std::errc() || end != text.data() + text.size())
            throw InvalidInput(std::string(flag) + " " + quote(text) + ": not a whole number");
        member(o) = value;
    };
    s.print = [member](const DeformationOptions& o) { return std::to_string(member(o)); };
    return s;
}

template <class Member>
OptionSpec on_off(const Head& h, Member member)
{
    OptionSpec s = from_head(h, ValueKind::Switch);
    s.apply = [member](DeformationOptions& o, std::string_view flag, std::string_view text) {
        if (text != "true" && text != "false")
            throw InvalidInput(std::string(flag) + " " + quote(text) + ": expected true|false");
        member(o) = text == "true";
    };
    s.print = [member](const DeformationOptions& o) { return std::string(member(o) ? "true" : "false"); };
    s.spelled = [member](const DeformationOptions& o) { return member(o); };
    return s;
}

// Spelled only where it differs from the default (options added after the first reports, so
// that the command lines those printed still read the same), or only for the volumetric method.
OptionSpec when_changed(OptionSpec s)
{
    s.spelled = [print = s.print](const DeformationOptions& o) { return print(o) != print(DeformationOptions{}); };
    return s;
}

bool volumetric(const DeformationOptions& o) { return o.method == Method::Volumetric; }

OptionSpec when_volumetric(OptionSpec s, bool changed_only)
{
    s.group = "Volumetric graph";
    s.spelled = [print = s.print, changed_only](const DeformationOptions& o) {
        return volumetric(o) && (!changed_only || print(o) != print(DeformationOptions{}));
    };
    return s;
}

// The graph's options: `volumetric_graph` refuses a value out of range without naming the
// option, so the table's range is checked on parsing.
OptionSpec graph_real(const Head& h, bool zero_allowed, double VolumetricGraphOptions::*member)
{
    OptionSpec s = real({h.flag, h.key, h.field, h.value_name, h.help, kGraphBuilding}, 0.0, kInfinity,
                        !zero_allowed, [member](auto& o) -> auto& { return o.graph.*member; });
    return when_volumetric(std::move(s), true);
}

OptionSpec graph_whole(const Head& h, int min, int max, int VolumetricGraphOptions::*member)
{
    OptionSpec s = integer({h.flag, h.key, h.field, h.value_name, h.help, kGraphBuilding}, min, max,
                           [member](auto& o) -> auto& { return o.graph.*member; });
    return when_volumetric(std::move(s), true);
}

std::vector<OptionSpec> make_table()
{
    using G = VolumetricGraphOptions;
    std::vector<OptionSpec> t;

    OptionSpec preset = from_head({"--preset", "preset", "", "NAME",
                                   "A set of choices, applied before the other options (which override it)", kEditing},
                                  ValueKind::Choice);
    preset.choices = {{"report", "the report's system: uniform, hops, linear, blend, LU"}};
    preset.apply = [](DeformationOptions& o, std::string_view flag, std::string_view text) {
        if (text != "report")
            throw InvalidInput(std::string(flag) + " " + quote(text) + ": expected report");
        o = DeformationOptions::report();
    };
    preset.spelled = [](const DeformationOptions&) { return false; };
    t.push_back(std::move(preset));

    t.push_back(choice<Weighting>({"--weights", "weights", "laplacian.weighting", "W", "Laplacian weights",
                                   kEditing, kCompare},
                                  [](auto& o) -> auto& { return o.laplacian.weighting; }));
    t.push_back(choice<Normalization>({"--normalization", "normalization", "laplacian.normalization", "N",
                                       "Divide each Laplacian row by its weight sum", kEditing},
                                      [](auto& o) -> auto& { return o.laplacian.normalization; }));
    t.push_back(choice<DegenerateTriangles>({"--degenerate", "degenerate_triangles", "laplacian.degenerate", "D",
                                             "What degenerate triangles do", kEditing},
                                            [](auto& o) -> auto& { return o.laplacian.degenerate; }));
    t.push_back(on_off({"--clamp", "clamp_negative", "laplacian.clamp_negative", "",
                        "Clamp negative cotangent weights to 0", kEditing},
                       [](auto& o) -> auto& { return o.laplacian.clamp_negative; }));
    t.push_back(when_changed(real({"--degenerate-tolerance", "degenerate_tolerance", "laplacian.degenerate_tolerance",
                                   "T", "A triangle is degenerate when 2·area ≤ T·(longest edge)²", kEditing},
                                  0.0, 1.0, false, [](auto& o) -> auto& { return o.laplacian.degenerate_tolerance; })));
    t.push_back(choice<DistanceKind>({"--distance", "distance", "strength.distance", "D",
                                      "Distance from the handle, over which the strength falls off", kStrength},
                                     [](auto& o) -> auto& { return o.strength.distance; }));

    OptionSpec falloff = from_head({"--falloff", "falloff", "strength.falloff", "F",
                                    "Strength falloff (sigmoid:A,B sets the sigmoid's constants)",
                                    kStrength},
                                   ValueKind::Falloff);
    falloff.choices = enum_names<FalloffKind>();
    falloff.apply = [](DeformationOptions& o, std::string_view flag, std::string_view text) {
        o.strength.falloff = parse_falloff(flag, text);
    };
    falloff.print = [](const DeformationOptions& o) { return falloff_name(o.strength.falloff); };
    t.push_back(std::move(falloff));

    t.push_back(when_changed(real({"--far-region", "far_region", "strength.far_region", "R",
                                   "Harmonic distance without a fixed set: 0 where the geodesic distance is at least R × its "
                                   "maximum", kStrength},
                                  0.0, 1.0, true, [](auto& o) -> auto& { return o.strength.far_region; })));
    t.push_back(choice<Interpolation>({"--interp", "interp", "interpolation", "I",
                                       "How a point's transform follows its strength", kEditing, kCompare},
                                      [](auto& o) -> auto& { return o.interpolation; }));
    t.push_back(choice<SolverKind>({"--solver", "solver", "solver", "S", "The factorisation", kEditing},
                                   [](auto& o) -> auto& { return o.solver; }));
    t.push_back(choice<Ordering>({"--ordering", "ordering", "ordering", "O",
                                  "Fill-reducing ordering of the CHOLMOD back ends", kEditing},
                                 [](auto& o) -> auto& { return o.ordering; }));
    t.push_back(choice<ConstraintMode>({"--constraints", "constraints", "constraints", "C",
                                        "How the handle and fixed set hold", kEditing},
                                       [](auto& o) -> auto& { return o.constraints; }));
    t.push_back(real({"--handle-weight", "handle_weight", "handle_weight", "W",
                      "Soft-constraint weight of the handle", kEditing},
                     kMinWeight, kMaxWeight, false, [](auto& o) -> auto& { return o.handle_weight; }));
    t.push_back(real({"--fixed-weight", "fixed_weight", "fixed_weight", "W",
                      "Soft-constraint weight of the fixed set", kEditing},
                     kMinWeight, kMaxWeight, false, [](auto& o) -> auto& { return o.fixed_weight; }));
    t.push_back(choice<Method>({"--method", "method", "method", "M", "The energy", kEditing, kCompare},
                               [](auto& o) -> auto& { return o.method; }));
    t.push_back(when_volumetric(choice<GraphEnergy>({"--graph-energy", "graph_energy", "graph_energy", "E",
                                                     "vgl: the graph term", kEditing},
                                                    [](auto& o) -> auto& { return o.graph_energy; }),
                                false));
    t.push_back(when_volumetric(real({"--graph-weight", "graph_weight", "graph_weight", "A",
                                      "vgl: α₀ of the graph term's weight α = α₀·|M|/|G| (surface vertices over "
                                      "graph points)", kEditing},
                                     kMinWeight, kMaxWeight, false, [](auto& o) -> auto& { return o.graph_weight; }),
                                false));
    OptionSpec shells = real({"--shell-fraction", "shell_fraction", "graph.shell_fraction", "F",
                              "vgl: the shells offset the surface simplified to this fraction of its vertices "
                              "(1: the surface itself)", kGraphBuilding},
                             0.0, 1.0, true, [](auto& o) -> auto& { return o.graph.shell_fraction; });
    t.push_back(when_volumetric(std::move(shells), true));
    t.push_back(when_volumetric(integer({"--shell-vertices", "shell_vertices", "graph.max_shell_vertices", "N",
                                         "vgl: at most this many shell vertices: a larger surface is simplified "
                                         "to this many (0: no limit)", kGraphBuilding},
                                        0, kInfinity, [](auto& o) -> auto& { return o.graph.max_shell_vertices; }),
                                true));
    t.push_back(graph_real({"--inner-fraction", "inner_fraction", "graph.inner_thickness_fraction", "F",
                            "vgl: inner shell target offset, as a fraction of the local thickness"},
                           false, &G::inner_thickness_fraction));
    t.push_back(graph_real({"--inner-max-offset", "inner_max_offset", "graph.inner_max_offset", "F",
                            "vgl: cap of the inner offset, as a fraction of the bounding-box diagonal"},
                           false, &G::inner_max_offset));
    t.push_back(graph_real({"--outer-fraction", "outer_fraction", "graph.outer_thickness_fraction", "F",
                            "vgl: outer shell target offset, as a fraction of the free space outside"},
                           false, &G::outer_thickness_fraction));
    t.push_back(graph_real({"--outer-max-offset", "outer_max_offset", "graph.outer_max_offset", "F",
                            "vgl: cap of the outer offset, as a fraction of the bounding-box diagonal (0: no "
                            "outer shell)"},
                           true, &G::outer_max_offset));
    t.push_back(graph_real({"--offset-slope", "offset_slope", "graph.offset_slope", "S",
                            "vgl: target offsets grow by at most this much per unit of distance along the edges"},
                           true, &G::offset_slope));
    t.push_back(graph_whole({"--offset-steps", "offset_steps", "graph.offset_steps", "N",
                             "vgl: steps from the surface to the target offset"},
                            1, 1000, &G::offset_steps));
    t.push_back(graph_whole({"--step-refinements", "step_refinements", "graph.step_refinements", "N",
                             "vgl: halvings of a vertex's step after an undone step, before it stops"},
                            0, 10, &G::step_refinements));
    t.push_back(graph_real({"--lattice-spacing", "lattice_spacing", "graph.lattice_spacing", "S",
                            "vgl: BCC lattice spacing, relative to the inner shell's mean edge length"},
                           false, &G::lattice_spacing));
    t.push_back(graph_real({"--lattice-budget", "lattice_budget", "graph.lattice_budget", "B",
                            "vgl: at most about this many lattice nodes per surface vertex (0: no limit)"},
                           true, &G::lattice_budget));
    t.push_back(graph_real({"--lattice-clearance", "lattice_clearance", "graph.lattice_clearance", "C",
                            "vgl: lattice nodes closer than this × spacing to the inner shell are dropped"},
                           true, &G::lattice_clearance));
    t.push_back(graph_real({"--shell-radius", "shell_radius", "graph.shell_connection_radius", "R",
                            "vgl: lattice nodes join the inner-shell vertices within this × spacing"},
                           false, &G::shell_connection_radius));
    OptionSpec graph_weights = choice<GraphWeighting>({"--graph-weights", "graph_weights", "graph.weighting", "W",
                                                       "vgl: graph Laplacian weights", kGraphBuilding},
                                                      [](auto& o) -> auto& { return o.graph.weighting; });
    t.push_back(when_volumetric(std::move(graph_weights), true));

    OptionSpec iterations =
        integer({"--rotation-iterations", "rotation_iterations", "rotation_iterations", "N",
                 "Local/global refinements: refit every point's rotation to its one-ring in the solution and "
                 "solve again, N times (0: the explicit transforms)", kEditing},
                0, kInfinity, [](auto& o) -> auto& { return o.rotation_iterations; });
    t.push_back(when_changed(std::move(iterations)));
    OptionSpec tolerance =
        real({"--rotation-tolerance", "rotation_tolerance", "rotation_tolerance", "T",
              "With --rotation-iterations: stop once an iteration moves no point farther than T × the "
              "bounding-box diagonal (0: every iteration runs)", kEditing},
             0.0, kInfinity, false, [](auto& o) -> auto& { return o.rotation_tolerance; });
    tolerance.spelled = [](const DeformationOptions& o) { return o.rotation_iterations > 0; };
    t.push_back(std::move(tolerance));
    t.push_back(on_off({"--preserve-volume", "preserve_volume", "preserve_volume", "",
                        "Hold every connected part's volume at its rest value (closed meshes)", kEditing},
                       [](auto& o) -> auto& { return o.preserve_volume; }));
    return t;
}

// A range bound as a reader writes it: 1e-8 rather than 1e-08, ∞.
std::string bound(double value)
{
    if (std::isinf(value))
        return value > 0 ? "∞" : "-∞";
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    std::string s = text;
    for (const char* exponent : {"e+0", "e+", "e-0"})
        if (const auto at = s.find(exponent); at != std::string::npos)
        {
            s.replace(at, std::string_view(exponent).size(), exponent[1] == '-' ? "e-" : "e");
            break;
        }
    return s;
}

// A Markdown cell: '|' would end it.
std::string cell(std::string_view text)
{
    std::string c;
    for (char ch : text)
    {
        if (ch == '|')
            c += '\\';
        c += ch;
    }
    return c;
}

std::string values_cell(const OptionSpec& s)
{
    std::string values(s.help);
    if (!s.choices.empty())
    {
        values += ": ";
        for (std::size_t k = 0; k < s.choices.size(); ++k)
        {
            values += (k == 0 ? "`" : ", `") + std::string(s.choices[k].name) + '`';
            if (!s.choices[k].description.empty())
                values += " (" + std::string(s.choices[k].description) + ')';
        }
    }
    else if (s.kind != ValueKind::Switch)
        values += "; " + std::string(s.value_name) + " in " + s.range_text();
    return cell(values);
}

std::string default_cell(const OptionSpec& s)
{
    const std::string text = s.default_text();
    if (text.empty())
        return "—";
    if (s.kind == ValueKind::Switch)
        return text == "true" ? "on" : "off";
    if (s.kind == ValueKind::Choice || s.kind == ValueKind::Falloff)
        return '`' + text + '`';
    return text;
}

}  // namespace

unsigned command_bit(std::string_view name)
{
    constexpr std::pair<std::string_view, Command> kNames[] = {{"deform", kDeform}, {"compare", kCompare},
                                                               {"bench", kBench},   {"view", kView},
                                                               {"field", kField},   {"graph", kGraph},
                                                               {"curve", kCurve}};
    for (const auto& [n, bit] : kNames)
        if (n == name)
            return bit;
    return 0;
}

void OptionSpec::set(DeformationOptions& options, std::string_view text, std::string_view name) const
{
    apply(options, name.empty() ? flag : name, text);
}

std::string OptionSpec::default_text() const { return print ? print(DeformationOptions{}) : std::string(); }

std::string OptionSpec::range_text() const
{
    if (min == 0.0 && max == 0.0)
        return "";
    return (min_open ? "(" : "[") + bound(min) + ", " + bound(max) + (std::isinf(max) ? ")" : "]");
}

const std::vector<OptionSpec>& option_table()
{
    static const std::vector<OptionSpec> table = make_table();
    return table;
}

const OptionSpec* find_flag(std::string_view flag)
{
    for (const OptionSpec& s : option_table())
        if (s.flag == flag)
            return &s;
    return nullptr;
}

const OptionSpec* find_key(std::string_view key)
{
    for (const OptionSpec& s : option_table())
        if (s.key == key)
            return &s;
    return nullptr;
}

const OptionSpec* find_field(std::string_view field)
{
    for (const OptionSpec& s : option_table())
        if (!field.empty() && s.field == field)
            return &s;
    return nullptr;
}

std::string option_flags(const DeformationOptions& o)
{
    std::string flags;
    for (const OptionSpec& s : option_table())
        if (s.spelled(o))
        {
            flags += (flags.empty() ? "" : " ") + std::string(s.flag);
            if (s.kind != ValueKind::Switch)
                flags += ' ' + s.print(o);
        }
    return flags;
}

std::string markdown_table()
{
    std::string md = "| option | values | default |\n| --- | --- | --- |\n";
    for (const OptionSpec& s : option_table())
        md += "| `" + std::string(s.flag) + "` | " + values_cell(s) + " | " + default_cell(s) + " |\n";
    return md;
}

double parse_number(std::string_view option, std::string_view text)
{
    double value = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || error != std::errc() || end != text.data() + text.size())
        throw InvalidInput(std::string(option) + " " + quote(text) + ": not a number");
    if (!std::isfinite(value))
        throw InvalidInput(std::string(option) + " " + quote(text) + ": not finite");
    return value;
}

namespace {

[[noreturn]] void refuse(std::string_view option, std::string_view text, const std::string& what)
{
    throw InvalidInput(std::string(option) + " " + quote(text) + ": " + what);
}

// Comma-separated finite numbers; a token that is not one is refused quoting the whole text.
std::vector<double> parse_list(std::string_view option, std::string_view whole, std::string_view text)
{
    std::vector<double> values;
    std::size_t start = 0;
    while (true)
    {
        const std::size_t comma = text.find(',', start);
        const std::string_view token = text.substr(start, comma - start);
        double value = 0.0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (token.empty() || error != std::errc() || end != token.data() + token.size() || !std::isfinite(value))
            refuse(option, whole, quote(token) + " is not a finite number");
        values.push_back(value);
        if (comma == std::string_view::npos)
            return values;
        start = comma + 1;
    }
}

std::size_t edit_distance(std::string_view a, std::string_view b)
{
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
    {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
        {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

}  // namespace

Vec3 parse_vec3(std::string_view option, std::string_view text)
{
    const auto v = parse_list(option, text, text);
    if (v.size() != 3)
        refuse(option, text, "expected three comma-separated numbers X,Y,Z");
    return {v[0], v[1], v[2]};
}

Rotation parse_rotation(std::string_view option, std::string_view text)
{
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos)
        refuse(option, text, "expected AXIS:DEGREES, AXIS one of x, y, z or AX,AY,AZ");
    const std::string_view axis = text.substr(0, colon);
    Rotation r;
    if (axis == "x" || axis == "X")
        r.axis = Vec3::UnitX();
    else if (axis == "y" || axis == "Y")
        r.axis = Vec3::UnitY();
    else if (axis == "z" || axis == "Z")
        r.axis = Vec3::UnitZ();
    else if (axis.find(',') == std::string_view::npos)
        refuse(option, text, "the axis " + quote(axis) + " is not x, y, z or three numbers AX,AY,AZ");
    else
    {
        const auto v = parse_list(option, text, axis);
        if (v.size() != 3)
            refuse(option, text, "the axis is x, y, z or three numbers AX,AY,AZ");
        r.axis = Vec3(v[0], v[1], v[2]);
        const double length = r.axis.stableNorm();
        if (!(length > 0.0) || !std::isfinite(length))
            refuse(option, text, "the axis must be a non-zero direction");
    }
    const auto degrees = parse_list(option, text, text.substr(colon + 1));
    if (degrees.size() != 1)
        refuse(option, text, "the angle is one number of degrees");
    r.degrees = degrees[0];
    return r;
}

std::string name_of(const OptionSpec& spec, Naming naming)
{
    return std::string(naming == Naming::Flag ? spec.flag : spec.key);
}

InvalidInput option_error(const InvalidOption& e, Naming naming, const std::string& context)
{
    const OptionSpec* s = find_field(e.field());
    return InvalidInput((s != nullptr ? name_of(*s, naming) : e.field()) + ": " + context + e.reason());
}

DeformationOptions options_from(const std::map<std::string, std::string, std::less<>>& given,
                                std::string_view command, Naming naming)
{
    for (const auto& entry : given)
        if (find_key(entry.first) == nullptr)
        {
            std::vector<std::string> names;
            for (const OptionSpec& s : option_table())
                names.push_back(name_of(s, naming));
            throw InvalidInput("unknown option " + quote(entry.first) + did_you_mean(entry.first, names));
        }
    const unsigned bit = command_bit(command);
    DeformationOptions o;
    for (const OptionSpec& s : option_table())  // --preset first: the others override it
    {
        const auto entry = given.find(s.key);
        if (entry == given.end())
            continue;
        const std::string& text = entry->second;
        if (s.lists != 0 && text.find(',') != std::string::npos)
        {
            if ((s.lists & bit) != 0)
                continue;  // a list: the command reads it
            throw InvalidInput(name_of(s, naming) + " " + quote(text) + ": " +
                               (command.empty() ? std::string("one value") : std::string(command) + " takes one value") +
                               " (compare takes several)");
        }
        s.set(o, text, name_of(s, naming));
    }
    // Only the viewer can start a refinement later; elsewhere the tolerance would be ignored.
    if (o.rotation_tolerance > 0.0 && o.rotation_iterations == 0 && bit != kView)
        throw InvalidInput(name_of(*find_key("rotation_tolerance"), naming) + ": needs " +
                           name_of(*find_key("rotation_iterations"), naming) +
                           " N > 0 (without a refinement there is nothing to stop)");
    try
    {
        validate(o);
    }
    catch (const InvalidOption& e)
    {
        throw option_error(e, naming);
    }
    return o;
}

Vec3 Pivot::at(const Positions& P, const VertexIndices& handle) const
{
    if (!centroid)
        return point;
    Vec3 c = Vec3::Zero();
    for (int i : handle)
        c += P.row(i).transpose();
    return handle.empty() ? c : Vec3(c / static_cast<double>(handle.size()));
}

Pivot parse_pivot(std::string_view option, std::string_view text)
{
    Pivot p;
    if (text == "centroid")
        p.centroid = true;
    else if (text != "origin")
        p.point = parse_vec3(option, text);
    return p;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates)
{
    const std::string* best = nullptr;
    std::size_t best_distance = 3;
    for (const std::string& c : candidates)
    {
        const std::size_t d = edit_distance(word, c);
        if (d < best_distance && 2 * d < word.size())
        {
            best = &c;
            best_distance = d;
        }
    }
    return best == nullptr ? "" : "; did you mean " + quote(*best) + "?";
}

Falloff parse_falloff(std::string_view option, std::string_view text)
{
    const std::size_t colon = text.find(':');
    Falloff f;
    f.kind = parse_enum<FalloffKind>(option, text.substr(0, colon));
    if (colon == std::string_view::npos)
        return f;
    const auto fail = [&](const char* what) {
        throw InvalidInput(std::string(option) + " " + quote(text) + ": " + what);
    };
    if (f.kind != FalloffKind::Sigmoid)
        fail("only sigmoid takes constants (sigmoid:A,B)");
    const std::string_view constants = text.substr(colon + 1);
    const std::size_t comma = constants.find(',');
    if (comma == std::string_view::npos || constants.find(',', comma + 1) != std::string_view::npos)
        fail("expected sigmoid:A,B");
    f.sigmoid_slope = parse_number(option, constants.substr(0, comma));
    f.sigmoid_offset = parse_number(option, constants.substr(comma + 1));
    return f;
}

Deformer open_session(const Mesh& mesh, const DeformationOptions& options, const std::string& input,
                      Naming naming, ProgressSink* progress)
{
    try
    {
        return Deformer(mesh, options, progress);
    }
    catch (const InvalidOption& e)
    {
        throw option_error(e, naming, printable(input) + ": ");
    }
    catch (const InvalidInput& e)
    {
        if (options.method != Method::Volumetric)
            throw;
        throw InvalidInput(name_of(*find_key("method"), naming) + " vgl: " + printable(input) + ": " + e.what());
    }
}

CurveTransformOptions parse_curve_scale(std::string_view option, std::string_view text)
{
    const auto fail = [&](const char* what) {
        throw InvalidInput(std::string(option) + " " + quote(text) + ": " + what);
    };
    CurveTransformOptions o;
    const std::size_t comma = text.find(',');
    if (text == "on" || text == "off")
        o.scaling = text == "on" ? CurveScaling::On : CurveScaling::Off;
    else if (text.rfind("clamped:", 0) != 0 || comma == std::string_view::npos)
        fail("expected on, off or clamped:MIN,MAX");
    else
    {
        o.scaling = CurveScaling::Clamped;
        o.min_scale = parse_number(option, text.substr(8, comma - 8));
        o.max_scale = parse_number(option, text.substr(comma + 1));
        if (!(o.min_scale > 0.0 && o.max_scale >= o.min_scale))
            fail("expected 0 < MIN <= MAX");
    }
    return o;
}

std::string falloff_name(const Falloff& f)
{
    std::string n(to_string(f.kind));
    if (f.kind == FalloffKind::Sigmoid)
        n += ':' + format_exact(f.sigmoid_slope) + ',' + format_exact(f.sigmoid_offset);
    return n;
}

std::string format_exact(double value)
{
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    return std::string(text, end);
}

std::string format_number(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", value);
    return text;
}

}  // namespace lapdeform::options
