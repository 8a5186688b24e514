// `lapdeform check`: read a mesh and say what validation finds, before anyone solves on it.

#include "arguments.h"
#include "commands.h"
#include "output.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/names.h>
#include <lapdeform/validation.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace lapdeform::cli {

namespace {

// The exit status when the mesh was read but deform would refuse it (1 is "cannot be read", as
// for every command; 2 a usage error; 3 an internal error).
constexpr int kNotDeformable = 4;

struct CheckArguments
{
    std::string input;
    bool json = false;
    bool strict = false;
    std::string degenerate = "skip";
    std::string non_manifold = "split";
    std::size_t examples = 5;
};

// What each index of a kind's examples means (validation.h documents the same order).
std::vector<const char*> example_fields(FindingKind kind)
{
    switch (kind)
    {
        case FindingKind::EmptyMesh: return {};
        case FindingKind::NonFiniteCoordinates: return {"vertex"};
        case FindingKind::CoordinateRange: return {"vertex"};
        case FindingKind::DegenerateTriangles: return {"face"};
        case FindingKind::DuplicateVertices: return {"vertex", "earlier_vertex"};
        case FindingKind::DuplicateFaces: return {"face", "earlier_face"};
        case FindingKind::IsolatedVertices: return {"vertex"};
        case FindingKind::NonManifoldEdges: return {"vertex", "vertex", "faces"};
        case FindingKind::NonManifoldVertices: return {"vertex", "fans"};
        case FindingKind::InconsistentOrientation: return {"vertex", "vertex"};
        case FindingKind::SplitVertices: return {"vertex", "file_vertex"};
        case FindingKind::Components: return {"vertices", "smallest_vertex"};
        case FindingKind::BoundaryLoops: return {"edges", "vertex"};
    }
    return {};
}

nlohmann::json example_json(FindingKind kind, const std::vector<int>& example)
{
    const auto fields = example_fields(kind);
    if (fields.size() == 2 && std::string(fields[0]) == fields[1])
        return example;  // an edge: its two vertices
    if (fields.size() == 3 && std::string(fields[0]) == fields[1])
        return {{"vertices", {example[0], example[1]}}, {fields[2], example[2]}};
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t i = 0; i < example.size() && i < fields.size(); ++i)
        j[fields[i]] = example[i];
    return j;
}

// "e.g. face 4 (earlier_face 1); edge 5-9 (faces 3); …".
std::string example_text(const Finding& f)
{
    if (f.examples.empty())
        return "";
    const auto fields = example_fields(f.kind);
    const bool edge = fields.size() >= 2 && std::string(fields[0]) == fields[1];
    std::string text = " — e.g.";
    for (std::size_t k = 0; k < f.examples.size(); ++k)
    {
        const auto& e = f.examples[k];
        const std::size_t n = std::min(e.size(), fields.size());
        if (n == 0)
            continue;
        text += k == 0 ? " " : "; ";
        std::size_t i = edge ? 2 : 1;
        text += edge ? "edge " + std::to_string(e[0]) + "-" + std::to_string(e[1])
                     : std::string(fields[0]) + " " + std::to_string(e[0]);
        for (const std::size_t first = i; i < n; ++i)
            text += (i == first ? " (" : ", ") + std::string(fields[i]) + " " + std::to_string(e[i]);
        if (n > (edge ? 2u : 1u))
            text += ")";
    }
    if (f.count > f.examples.size())
        text += "; …";
    return text;
}

nlohmann::json groups_json(const MeshReport& report)
{
    nlohmann::json groups = nlohmann::json::array();
    for (const GroupSummary& g : report.groups)
        groups.push_back({{"name", g.name}, {"vertices", g.vertices}, {"faces", g.faces}});
    return groups;
}

// "bounds   [-1, -0.5, 0] to [1, 0.5, 2], diagonal 2.45".
std::string bounds_text(const MeshReport& report)
{
    const auto vector = [](const Vec3& v) {
        return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
    };
    return vector(report.scale.box_min) + " to " + vector(report.scale.box_max) + ", diagonal " +
           format_number(report.scale.diagonal());
}

bool fails(const MeshReport& report, bool strict)
{
    for (const Finding& f : report.findings)
        if (f.severity == Severity::Error || (strict && f.severity == Severity::Warning))
            return true;
    return false;
}

void run(const CheckArguments& a)
{
    ReadOptions read;
    read.non_manifold = a.non_manifold == "refuse" ? NonManifoldPolicy::Refuse : NonManifoldPolicy::Split;
    ValidationOptions options;
    options.degenerate = parse_enum<DegenerateTriangles>("--degenerate", a.degenerate);
    options.max_examples = a.examples;

    const MeshFile file = read_mesh(a.input, read);  // an unreadable file throws: exit 1
    const MeshReport report = validate_mesh(file, options);
    const bool failed = fails(report, a.strict);

    if (a.json)
    {
        nlohmann::json findings = nlohmann::json::array();
        for (const Finding& f : report.findings)
        {
            nlohmann::json examples = nlohmann::json::array();
            for (const auto& e : f.examples)
                examples.push_back(example_json(f.kind, e));
            findings.push_back({{"kind", to_string(f.kind)},
                                {"severity", to_string(f.severity)},
                                {"count", f.count},
                                {"message", f.message},
                                {"examples", examples}});
        }
        const nlohmann::json j = {
            {"input", a.input},
            {"vertices", report.vertices},
            {"file_vertices", report.file_vertices},
            {"faces", report.faces},
            {"edges", report.edges},
            {"components", report.components},
            {"file_components", report.file_components},
            {"boundary_loops", report.boundary_loops},
            {"bounding_box", {{"min", {report.scale.box_min.x(), report.scale.box_min.y(), report.scale.box_min.z()}},
                              {"max", {report.scale.box_max.x(), report.scale.box_max.y(), report.scale.box_max.z()}}}},
            {"groups", groups_json(report)},
            {"deformable", report.deformable()},
            {"passed", !failed},
            {"notices", file.notices},
            {"findings", findings},
        };
        std::cout << format_json(j);
    }
    else
    {
        std::cout << "mesh     " << a.input << ": " << report.vertices << " vertices";
        if (report.vertices != report.file_vertices)
            std::cout << " (" << report.file_vertices << " in the file)";
        std::cout << ", " << report.faces << " faces, " << report.edges << " edges, "
                  << report.components << " component(s)";
        if (report.file_components != report.components)
            std::cout << " (" << report.file_components << " in the file)";
        std::cout << ", " << report.boundary_loops
                  << " boundary loop(s)\n";
        std::cout << "bounds   " << bounds_text(report) << '\n';
        for (const GroupSummary& g : report.groups)
            std::cout << "group    " << printable(g.name) << ": " << g.vertices << " vertices, " << g.faces
                      << " faces\n";
        for (const auto& notice : file.notices)
            std::cout << "read     " << notice << '\n';
        for (const Finding& f : report.findings)
        {
            std::string severity(to_string(f.severity));
            severity.resize(8, ' ');
            std::cout << severity << ' ' << to_string(f.kind) << ": " << f.message
                      << example_text(f) << '\n';
        }
        std::cout << "result   "
                  << (report.deformable() ? "deformable" : "not deformable: deform refuses it")
                  << (failed && report.deformable() ? " (failed: --strict and warnings)" : "")
                  << '\n';
    }
    std::cout.flush();
    if (failed)
        throw ExitStatus{kNotDeformable};
}

}  // namespace

void add_check_command(CLI::App& app)
{
    auto args = std::make_shared<CheckArguments>();
    CLI::App* cmd = app.add_subcommand(
        "check", "Validate a mesh: degenerate triangles, duplicates, isolated and non-manifold "
                 "vertices, orientation, components, boundaries.");
    cmd->footer("Exit status: 0 when the mesh can be deformed (warnings and notes are printed), "
                "1 when it cannot be read (one line on stderr, as deform says it), 2 on a usage "
                "error, 4 when it was read but deform refuses it (an error finding, or with "
                "--strict any warning).");
    cmd->add_option("input", args->input, "Input mesh (.obj, .off, .ply, .stl)")->required();
    cmd->add_flag("--json", args->json, "Print the findings as JSON on stdout");
    cmd->add_flag("--strict", args->strict, "Exit with 4 on warnings as well as on errors");
    cmd->add_option("--degenerate", args->degenerate,
                    names_of<DegenerateTriangles>() +
                        ": as deform's option; error makes degenerate triangles an error")
        ->capture_default_str();
    cmd->add_option("--non-manifold", args->non_manifold,
                    "split|refuse: as deform's option; refuse makes a non-manifold file unreadable")
        ->capture_default_str()
        ->check(CLI::IsMember({"split", "refuse"}));
    cmd->add_option("--examples", args->examples, "Examples listed per finding")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000));
    cmd->callback([args] { run(*args); });
}

}  // namespace lapdeform::cli
