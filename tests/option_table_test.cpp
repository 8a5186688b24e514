// The driver's option table against the options structs it covers, the library's validation and
// the README.

#include "test_meshes.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/options/option_table.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>

namespace lapdeform {
namespace {

using options::OptionSpec;
using options::ValueKind;

// The number of members of an aggregate: the most initialisers `T{…}` takes. A member of
// aggregate type takes one initialiser (it converts from `AnyMember`), so nested structs count
// once.
struct AnyMember
{
    template <class T>
    operator T() const;  // never defined: only used unevaluated
};

template <class T, class... Members>
constexpr auto takes(int) -> decltype(T{std::declval<Members>()...}, true)
{
    return true;
}

template <class T, class... Members>
constexpr bool takes(...)
{
    return false;
}

template <class T, class... Members>
constexpr std::size_t member_count()
{
    if constexpr (takes<T, Members..., AnyMember>(0))
        return member_count<T, Members..., AnyMember>();
    else
        return sizeof...(Members);
}

// Every spelling of every entry's value: the choices, or numbers inside and at its range.
std::vector<std::string> values_of(const OptionSpec& s)
{
    switch (s.kind)
    {
    case ValueKind::Switch: return {"true", "false"};
    case ValueKind::Choice:
    {
        std::vector<std::string> v;
        for (const EnumName& c : s.choices)
            v.emplace_back(c.name);
        return v;
    }
    case ValueKind::Falloff: return {"linear", "sigmoid:56,12", "sigmoid:3,0.5", "smoothstep", "none"};
    case ValueKind::Integer: return {std::to_string(static_cast<int>(s.min)), std::to_string(static_cast<int>(s.min) + 1)};
    case ValueKind::Real: return {options::format_exact(s.min_open ? s.min + 0.25 * (std::min(s.max, 1.0) - s.min) : s.min),
                                  options::format_exact(std::isinf(s.max) ? 7.5 : s.max)};
    }
    return {};
}

std::vector<std::string> prints(const DeformationOptions& o)
{
    std::vector<std::string> p;
    for (const OptionSpec& s : options::option_table())
        p.push_back(s.print ? s.print(o) : "");
    return p;
}

// A command line of `option_flags`, read back through the table.
DeformationOptions parse_flags(const std::string& flags)
{
    DeformationOptions o;
    std::istringstream words(flags);
    std::string flag;
    while (words >> flag)
    {
        const OptionSpec* s = options::find_flag(flag);
        if (s == nullptr)
        {
            ADD_FAILURE() << "unknown flag " << flag << " in " << flags;
            return o;
        }
        std::string value = "true";
        if (s->kind != ValueKind::Switch)
            words >> value;
        s->set(o, value);
    }
    return o;
}

TEST(OptionTable, EveryFieldOfTheOptionsHasExactlyOneEntry)
{
    // DeformationOptions' members, its three option structs each standing for their own members
    // (the falloff, a struct of kind and constants, is one option).
    constexpr std::size_t fields = member_count<DeformationOptions>() - 3 + member_count<LaplacianOptions>() +
                                   member_count<StrengthOptions>() + member_count<VolumetricGraphOptions>();
    static_assert(member_count<LaplacianOptions>() == 5 && member_count<StrengthOptions>() == 3,
                  "a new member of LaplacianOptions or StrengthOptions needs an entry in the option table");
    std::set<std::string_view> flags, keys, named;
    std::size_t with_field = 0;
    for (const OptionSpec& s : options::option_table())
    {
        EXPECT_TRUE(flags.insert(s.flag).second) << s.flag;
        EXPECT_TRUE(keys.insert(s.key).second) << s.key;
        EXPECT_FALSE(s.help.empty()) << s.flag;
        EXPECT_NE(s.commands, 0u) << s.flag;
        if (s.field.empty())
            continue;
        ++with_field;
        EXPECT_TRUE(named.insert(s.field).second) << s.field;
        EXPECT_TRUE(s.print && s.apply && s.spelled) << s.flag;
    }
    EXPECT_EQ(with_field, fields) << "an options field without an entry, or an entry without a field";

    // Each entry sets its own field: changing one changes no other entry's value.
    const std::vector<std::string> defaults = prints(DeformationOptions{});
    const auto& table = options::option_table();
    for (std::size_t k = 0; k < table.size(); ++k)
    {
        if (table[k].field.empty())
            continue;
        for (const std::string& value : values_of(table[k]))
        {
            DeformationOptions o;
            table[k].set(o, value);
            const std::vector<std::string> changed = prints(o);
            for (std::size_t j = 0; j < table.size(); ++j)
            {
                if (j == k)
                    continue;
                EXPECT_EQ(changed[j], defaults[j]) << table[k].flag << ' ' << value << " changed " << table[j].flag;
            }
        }
    }
}

TEST(OptionTable, DefaultsAndEveryValueReadBack)
{
    const DeformationOptions report = DeformationOptions::report();
    for (const OptionSpec& s : options::option_table())
    {
        if (!s.print)
            continue;
        // The default text is the default: applied over other options, it prints as itself.
        DeformationOptions o = report;
        s.set(o, s.default_text());
        EXPECT_EQ(s.print(o), s.default_text()) << s.flag;
        EXPECT_EQ(s.print(o), s.print(DeformationOptions{})) << s.flag;
        for (const std::string& value : values_of(s))
        {
            DeformationOptions v;
            s.set(v, value);
            EXPECT_EQ(s.print(v), value) << s.flag;
        }
    }
}

TEST(OptionTable, TheFlagsOfASessionReproduceIt)
{
    EXPECT_EQ(options::option_flags(DeformationOptions{}),
              "--weights cotan --normalization row --degenerate skip --distance geodesic --falloff smoothstep "
              "--interp slerp --solver auto --ordering auto --constraints soft --handle-weight 1 --fixed-weight 1 "
              "--method surface");
    DeformationOptions o = DeformationOptions::report();
    o.laplacian.clamp_negative = true;
    o.laplacian.degenerate_tolerance = 1e-6;
    o.strength.falloff = {FalloffKind::Sigmoid, 56.0, 12.0};
    o.method = Method::Volumetric;
    o.graph.lattice_spacing = 0.75;
    o.graph.offset_steps = 6;
    o.graph.weighting = GraphWeighting::Uniform;
    o.graph_weight = 10.0;
    o.rotation_iterations = 4;
    o.rotation_tolerance = 1e-3;
    o.preserve_volume = true;
    const std::string flags = options::option_flags(o);
    EXPECT_EQ(prints(parse_flags(flags)), prints(o)) << flags;
    // The volumetric graph's options are spelled for the volumetric method alone.
    o.method = Method::Surface;
    EXPECT_EQ(options::option_flags(o).find("--lattice-spacing"), std::string::npos);
}

TEST(OptionTable, TheLibraryRefusesEveryValueOutOfTheTablesRange)
{
    for (const OptionSpec& s : options::option_table())
    {
        if (s.range_text().empty())
            continue;
        SCOPED_TRACE(std::string(s.flag));
        DeformationOptions inside;
        for (const std::string& value : values_of(s))
            s.set(inside, value);
        EXPECT_NO_THROW(validate(inside));
        // Just outside: the open bound itself, or a step beyond a closed one (a whole step for an
        // integer).
        const double step = s.kind == ValueKind::Integer ? 1.0 : 1e-3 * std::max(1.0, std::abs(s.min));
        std::vector<double> outside = {s.min_open ? s.min : s.min - step};
        if (!std::isinf(s.max))
            outside.push_back(s.kind == ValueKind::Integer ? s.max + 1.0 : s.max * (1.0 + 1e-3));
        for (double bad : outside)
        {
            const std::string text = s.kind == ValueKind::Integer ? std::to_string(static_cast<int>(bad))
                                                                  : options::format_exact(bad);
            DeformationOptions o;
            s.set(o, text);
            try
            {
                validate(o);
                ADD_FAILURE() << text << " accepted";
            }
            catch (const InvalidOption& e)
            {
                EXPECT_EQ(e.field(), s.field) << e.what();
                EXPECT_EQ(options::find_field(e.field()), &s);
            }
        }
    }
}

TEST(OptionTable, TheLibraryNamesTheFieldsItRefusesWithoutARange)
{
    const auto field_refused = [](const DeformationOptions& o, const Mesh& mesh) {
        try
        {
            validate(o, mesh);
        }
        catch (const InvalidOption& e)
        {
            EXPECT_NE(options::find_field(e.field()), nullptr) << e.field();
            return e.field();
        }
        return std::string("none");
    };
    const Mesh sphere = make_icosphere(1);
    DeformationOptions o;
    o.strength.falloff = {FalloffKind::Sigmoid, -56.0, 12.0};
    EXPECT_EQ(field_refused(o, sphere), "strength.falloff");
    o.strength.falloff = {FalloffKind::Sigmoid, 56.0, std::nan("")};
    EXPECT_EQ(field_refused(o, sphere), "strength.falloff");
    o = {};
    o.preserve_volume = true;
    EXPECT_EQ(field_refused(o, sphere), "none");  // closed
    EXPECT_EQ(field_refused(o, make_grid(3, 3)), "preserve_volume");
    // The Deformer refuses them as `validate` does.
    EXPECT_THROW(Deformer(make_grid(3, 3), o), InvalidOption);
    if (!solver_available(SolverKind::Cholmod))
    {
        o = {};
        o.solver = SolverKind::Cholmod;
        EXPECT_EQ(field_refused(o, sphere), "solver");
    }
}

std::string read_text(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(OptionTable, TheReadmeShowsTheTable)
{
    // The README's option table holds the table's rows, together and in order, between its own
    // rows for the edit (selections, transform) and the outputs.
    const std::string readme = read_text(std::filesystem::path(LAPDEFORM_SOURCE_DIR) / "README.md");
    const std::string table = options::markdown_table();
    const std::string header = table.substr(0, table.find("|\n", table.find("| ---")) + 2);
    const std::string rows = table.substr(header.size());
    const std::size_t at = readme.find(header);
    ASSERT_NE(at, std::string::npos) << "README.md has no option table";
    EXPECT_NE(readme.find(rows, at), std::string::npos)
        << "README.md's option table disagrees with options/src/option_table.cpp; its rows are:\n"
        << rows;
}

TEST(OptionValues, RotationsAndVectorsParseOrSayWhatIsWrong)
{
    const options::Rotation x = options::parse_rotation("--rotate", "x:-15");
    EXPECT_EQ(x.axis, Vec3::UnitX());
    EXPECT_EQ(x.degrees, -15.0);
    const options::Rotation free = options::parse_rotation("--rotate", "1,1,0:30");
    EXPECT_EQ(free.axis, Vec3(1, 1, 0));
    EXPECT_EQ(options::parse_vec3("--pivot", "1,-2.5,3e2"), Vec3(1, -2.5, 300));
    const auto message = [](const char* text) {
        try
        {
            options::parse_rotation("--rotate", text);
        }
        catch (const InvalidInput& e)
        {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(message("q:-15"), "--rotate 'q:-15': the axis 'q' is not x, y, z or three numbers AX,AY,AZ");
    EXPECT_EQ(message("x"), "--rotate 'x': expected AXIS:DEGREES, AXIS one of x, y, z or AX,AY,AZ");
    EXPECT_EQ(message("0,0,0:5"), "--rotate '0,0,0:5': the axis must be a non-zero direction");
    EXPECT_EQ(message("x:ten"), "--rotate 'x:ten': 'ten' is not a finite number");
    EXPECT_THROW(options::parse_vec3("--pivot", "1,2"), InvalidInput);
}

TEST(OptionValues, DidYouMeanNamesTheClosestCandidateWithinTwoEdits)
{
    const std::vector<std::string> flags = {"--weights", "--interp", "--distance", "--fixed"};
    EXPECT_EQ(options::did_you_mean("--weight", flags), "; did you mean '--weights'?");
    EXPECT_EQ(options::did_you_mean("--distnace", flags), "; did you mean '--distance'?");
    EXPECT_EQ(options::did_you_mean("--fix", flags), "; did you mean '--fixed'?");
    EXPECT_EQ(options::did_you_mean("--colour", flags), "");
    EXPECT_EQ(options::did_you_mean("ab", {"xy"}), "") << "two edits of two letters is no match";
}

TEST(OptionTable, CurveScaleReadsEachFormAndNamesTheOptionItRefuses)
{
    EXPECT_EQ(options::parse_curve_scale("--scale", "on").scaling, CurveScaling::On);
    EXPECT_EQ(options::parse_curve_scale("--scale", "off").scaling, CurveScaling::Off);
    const CurveTransformOptions clamped = options::parse_curve_scale("--scale", "clamped:0.5,2");
    EXPECT_EQ(clamped.scaling, CurveScaling::Clamped);
    EXPECT_EQ(clamped.min_scale, 0.5);
    EXPECT_EQ(clamped.max_scale, 2.0);
    EXPECT_EQ(options::parse_curve_scale("scale", "clamped:1,1").max_scale, 1.0) << "MIN = MAX holds the scale";
    for (const char* bad : {"maybe", "clamped", "clamped:2,1", "clamped:0,1", "clamped:a,1", "clamped:1,nan"})
    {
        try
        {
            options::parse_curve_scale("--scale", bad);
            ADD_FAILURE() << bad << " was accepted";
        }
        catch (const InvalidInput& e)
        {
            EXPECT_EQ(std::string(e.what()).rfind("--scale", 0), 0u) << e.what();
        }
    }
}

}  // namespace
}  // namespace lapdeform
