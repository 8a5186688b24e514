#include <lapdeform/options/edit_table.h>

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>

#include <algorithm>
#include <charconv>
#include <iterator>

namespace lapdeform::options {

namespace {

// Beyond this an animation is a mistake in the words, not a session.
constexpr int kMaxFrames = 10000;

// Every subcommand that edits; those that take a transform; those that take a region.
constexpr unsigned kSelecting = kDeform | kCompare | kBench | kView | kField | kCurve;
constexpr unsigned kTransforming = kDeform | kCompare | kBench | kView;
// The field has no region; the viewer and a curve edit move the whole mesh.
constexpr unsigned kRegion = kSelecting & ~kField & ~kView & ~kCurve;
// The curve takes the handle's place; the viewer picks a handle in its window.
constexpr unsigned kHandle = kSelecting & ~kCurve;
constexpr unsigned kHandleRequired = kHandle & ~kView;
// A .sel file stands for the selections where they are words on the command line: the viewer
// keeps its selections as words (its handle can be picked again), and a curve's handle is the curve.
constexpr unsigned kSel = kHandle & ~kView;

EditWordSpec selection(std::string_view flag, std::string_view key, std::string_view help, unsigned commands,
                       unsigned required, std::vector<std::string> EditWords::*member)
{
    EditWordSpec s;
    s.flag = flag;
    s.key = key;
    s.value_name = "SEL";
    s.help = help;
    s.commands = commands;
    s.required = required;
    s.repeatable = true;
    s.apply = [member](EditWords& w, std::string_view, std::string_view text) { (w.*member).emplace_back(text); };
    s.print = [](const EditWords&) { return std::string(); };
    return s;
}

std::string vec3_text(const Vec3& v)
{
    return format_exact(v.x()) + ',' + format_exact(v.y()) + ',' + format_exact(v.z());
}

std::string axis_text(const Vec3& axis)
{
    if (axis == Vec3::UnitX())
        return "x";
    if (axis == Vec3::UnitY())
        return "y";
    if (axis == Vec3::UnitZ())
        return "z";
    return vec3_text(axis);
}

std::vector<EditWordSpec> make_table()
{
    std::vector<EditWordSpec> t;
    t.push_back(selection("--handle", "handle", "Handle selection SEL (repeatable: the union)", kHandle, kHandleRequired,
                          &EditWords::handle));
    t.push_back(selection("--fixed", "fixed", "Fixed selection SEL (repeatable: the union)", kSelecting, 0,
                          &EditWords::fixed));

    EditWordSpec rotate;
    rotate.flag = "--rotate";
    rotate.key = "rotate";
    rotate.value_name = "AXIS:DEG";
    rotate.help = "Handle rotation AXIS:DEG, AXIS x, y, z or AX,AY,AZ";
    rotate.commands = kTransforming;
    rotate.apply = [](EditWords& w, std::string_view name, std::string_view text) {
        w.rotate = parse_rotation(name, text);
    };
    rotate.print = [](const EditWords& w) { return axis_text(w.rotate.axis) + ':' + format_exact(w.rotate.degrees); };
    t.push_back(std::move(rotate));

    EditWordSpec pivot;
    pivot.flag = "--pivot";
    pivot.key = "pivot";
    pivot.value_name = "P";
    pivot.help = "Rotation centre: origin (as in the report), centroid (of the handle) or X,Y,Z";
    pivot.default_shown = true;
    pivot.commands = kTransforming;
    pivot.apply = [](EditWords& w, std::string_view name, std::string_view text) {
        w.pivot = parse_pivot(name, text);
    };
    pivot.print = [](const EditWords& w) {
        if (w.pivot.centroid)
            return std::string("centroid");
        return w.pivot.point.isZero(0.0) ? std::string("origin") : vec3_text(w.pivot.point);
    };
    t.push_back(std::move(pivot));

    EditWordSpec translate;
    translate.flag = "--translate";
    translate.key = "translate";
    translate.value_name = "DX,DY,DZ";
    translate.help = "Handle translation DX,DY,DZ after the rotation";
    translate.commands = kTransforming;
    translate.apply = [](EditWords& w, std::string_view name, std::string_view text) {
        w.translate = parse_vec3(name, text);
    };
    translate.print = [](const EditWords& w) { return vec3_text(w.translate); };
    t.push_back(std::move(translate));

    t.push_back(selection("--roi", "roi", "Region of interest SEL: only it (and the handle) moves; repeatable",
                          kRegion, 0, &EditWords::roi));

    EditWordSpec sel;
    sel.flag = "--sel";
    sel.key = "sel";
    sel.value_name = "FILE";
    sel.help = "A .sel file (one 0, 1 or 2 per vertex: fixed, free, handle) giving the handle, the fixed set and "
               "the region at once";
    sel.commands = kSel;
    sel.replaces = {"handle", "fixed", "roi"};
    sel.apply = [](EditWords& w, std::string_view, std::string_view text) { w.sel = std::string(text); };
    sel.print = [](const EditWords& w) { return w.sel; };
    t.push_back(std::move(sel));

    EditWordSpec frames;
    frames.flag = "--frames";
    frames.key = "frames";
    frames.value_name = "N";
    frames.help = "Poses from the identity to the full transform, on one factorisation (at most 10000)";
    frames.default_shown = true;
    frames.commands = kDeform;
    frames.apply = [](EditWords& w, std::string_view name, std::string_view text) {
        int value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < 1 ||
            value > kMaxFrames)
            throw InvalidInput(std::string(name) + " " + quote(text) + ": must be a whole number between 1 and " +
                               std::to_string(kMaxFrames));
        w.frames = value;
    };
    frames.print = [](const EditWords& w) { return std::to_string(w.frames); };
    t.push_back(std::move(frames));

    EditWordSpec non_manifold;
    non_manifold.flag = "--non-manifold";
    non_manifold.key = "non_manifold";
    non_manifold.value_name = "P";
    non_manifold.help = "split|refuse: faces at non-manifold edges or vertices get their own vertex copies, or the "
                        "file is refused";
    non_manifold.default_shown = true;
    non_manifold.commands = kSelecting;
    non_manifold.choices = {"split", "refuse"};
    non_manifold.apply = [](EditWords& w, std::string_view name, std::string_view text) {
        if (text != "split" && text != "refuse")
            throw InvalidInput(std::string(name) + " " + quote(text) + ": expected split|refuse");
        w.non_manifold = text == "split" ? NonManifoldPolicy::Split : NonManifoldPolicy::Refuse;
    };
    non_manifold.print = [](const EditWords& w) {
        return std::string(w.non_manifold == NonManifoldPolicy::Split ? "split" : "refuse");
    };
    t.push_back(std::move(non_manifold));
    return t;
}

std::string name_of(const EditWordSpec& s, Naming naming) { return std::string(naming == Naming::Flag ? s.flag : s.key); }

// The union of a set's selections, the word named in errors.
VertexIndices union_of(const std::vector<std::string>& specs, const MeshFile& file, const std::string& name)
{
    try
    {
        return select_union(specs, file.mesh, file.groups);
    }
    catch (const Error& e)
    {
        throw InvalidInput(name + ": " + e.what());
    }
}

}  // namespace

std::string EditWordSpec::default_text() const { return default_shown ? print(EditWords{}) : std::string(); }

const std::vector<EditWordSpec>& edit_table()
{
    static const std::vector<EditWordSpec> table = make_table();
    return table;
}

const EditWordSpec* find_edit_key(std::string_view key)
{
    for (const EditWordSpec& s : edit_table())
        if (s.key == key)
            return &s;
    return nullptr;
}

const EditWordSpec* find_edit_flag(std::string_view flag)
{
    for (const EditWordSpec& s : edit_table())
        if (s.flag == flag)
            return &s;
    return nullptr;
}

EditWords edit_words_from(const EditTexts& given, std::string_view command, Naming naming)
{
    const unsigned bit = command_bit(command);
    const auto takes = [&](const EditWordSpec& s) { return command.empty() || (s.commands & bit) != 0; };
    for (const auto& [key, texts] : given)
    {
        const EditWordSpec* s = find_edit_key(key);
        if (s == nullptr || !takes(*s))
        {
            std::vector<std::string> names;
            for (const EditWordSpec& known : edit_table())
                if (takes(known))
                    names.push_back(name_of(known, naming));
            throw InvalidInput("unknown edit word " + quote(key) +
                               (command.empty() ? std::string() : " of " + std::string(command)) +
                               did_you_mean(key, names));
        }
        if (!s->repeatable && texts.size() > 1)
            throw InvalidInput(name_of(*s, naming) + ": given " + std::to_string(texts.size()) +
                               " times; it takes one value");
    }
    const auto is_given = [&](std::string_view key) {
        const auto entry = given.find(key);
        return entry != given.end() && !entry->second.empty();
    };
    // The words a given word stands for are neither needed nor allowed beside it.
    std::vector<std::string_view> replaced;
    for (const EditWordSpec& s : edit_table())
        if (is_given(s.key))
            for (std::string_view key : s.replaces)
            {
                if (is_given(key))
                    throw InvalidInput(name_of(s, naming) + " gives " + name_of(*find_edit_key(key), naming) +
                                       " already: give one or the other");
                replaced.push_back(key);
            }
    EditWords w;
    for (const EditWordSpec& s : edit_table())
    {
        const auto entry = given.find(s.key);
        if (entry == given.end() || entry->second.empty())
        {
            const bool stood_for = std::find(replaced.begin(), replaced.end(), s.key) != replaced.end();
            if ((s.required & bit) != 0 && !stood_for)
                throw InvalidInput(name_of(s, naming) + ": required (a selection SEL)");
            continue;
        }
        const std::string name = name_of(s, naming);
        for (const std::string& text : entry->second)
            s.apply(w, name, text);
    }
    return w;
}

ResolvedEdit resolve_edit(const EditWords& words, const MeshFile& file, const DeformationOptions& options,
                          const std::string& input, Naming naming)
{
    ResolvedEdit edit;
    // What `lapdeform check` would say, before anything is solved: errors refuse the mesh,
    // warnings (each handled by a documented policy) are the caller's to print.
    ValidationOptions validation;
    validation.degenerate = options.laplacian.degenerate;
    validation.weighting = options.laplacian.weighting;
    edit.report = validate_mesh(file, validation);
    for (const Finding& f : edit.report.findings)
        if (f.severity == Severity::Error)
            throw InvalidInput(printable(input) + ": " + f.message);
    // What the options ask of the mesh, before the selections: the Deformer's own check, early.
    try
    {
        validate(options, file.mesh);
    }
    catch (const InvalidOption& e)
    {
        throw option_error(e, naming, printable(input) + ": ");
    }

    const auto name = [&](std::string_view key) { return name_of(*find_edit_key(key), naming); };
    if (!words.sel.empty())
    {
        SelRoles roles;
        try
        {
            roles = read_sel_file(words.sel, file.mesh.n_vertices());
        }
        catch (const Error& e)
        {
            throw InvalidInput(name("sel") + ": " + e.what());
        }
        edit.handle = std::move(roles.handle);
        edit.fixed = std::move(roles.fixed);
        edit.region = std::move(roles.roi);
    }
    else
    {
        edit.handle = union_of(words.handle, file, name("handle"));
        edit.fixed = union_of(words.fixed, file, name("fixed"));
        edit.region = union_of(words.roi, file, name("roi"));
    }
    VertexIndices both;
    std::set_intersection(edit.handle.begin(), edit.handle.end(), edit.fixed.begin(), edit.fixed.end(),
                          std::back_inserter(both));
    if (!both.empty())
        throw InvalidInput(name("handle") + " and " + name("fixed") + " overlap in " + std::to_string(both.size()) +
                           " vertices (first: vertex " + std::to_string(both.front()) + ")");
    edit.transform = HandleTransform::rotation_about(words.rotate.axis, words.rotate.degrees,
                                                     words.pivot.at(positions(file.mesh), edit.handle),
                                                     words.translate);
    return edit;
}

std::vector<std::filesystem::path> frame_paths(const std::filesystem::path& output, int frames)
{
    if (frames <= 1)
        return {output};
    int digits = 3;
    for (int n = frames - 1; n >= 1000; n /= 10)
        ++digits;
    std::vector<std::filesystem::path> paths;
    for (int k = 0; k < frames; ++k)
    {
        std::string number = std::to_string(k);
        number.insert(0, static_cast<std::size_t>(digits) - number.size(), '0');
        std::filesystem::path p = output;
        p.replace_filename(output.stem().string() + "_" + number + output.extension().string());
        paths.push_back(p);
    }
    return paths;
}

std::string shrinking_text(const std::vector<OptionChange>& changes, Naming naming)
{
    std::string text;
    for (std::size_t k = 0; k < changes.size(); ++k)
    {
        const OptionChange& c = changes[k];
        text += k == 0 ? "; it shrinks with " : k + 1 == changes.size() ? " or " : ", ";
        std::string name = c.field, value_name = "VALUE";
        if (const OptionSpec* option = find_field(c.field))
        {
            name = name_of(*option, naming);
            value_name = std::string(option->value_name);
        }
        else if (const EditWordSpec* word = find_edit_key(c.field))
        {
            name = name_of(*word, naming);
            value_name = std::string(word->value_name);
        }
        const char* assign = naming == Naming::Flag ? " " : "=";
        if (!c.value.empty())
            text += name + assign + (naming == Naming::Flag ? c.value : "'" + c.value + "'");
        else if (find_edit_key(c.field) != nullptr)  // a selection: the user's to make
            text += name + assign + value_name;
        else
            text += "a smaller " + name + (naming == Naming::Flag ? " " + value_name : "");
    }
    return text;
}

std::string too_large_message(const TooLargeError& error, Naming naming)
{
    return error.problem() + shrinking_text(error.suggestions(), naming);
}

}  // namespace lapdeform::options
