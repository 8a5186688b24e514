#include <lapdeform/report/mesh_check.h>

#include <lapdeform/errors.h>
#include <lapdeform/options/option_table.h>

#include <algorithm>
#include <sstream>

namespace lapdeform::report {

namespace {

nlohmann::json groups_json(const MeshReport& report)
{
    nlohmann::json groups = nlohmann::json::array();
    for (const GroupSummary& g : report.groups)
        groups.push_back({{"name", g.name}, {"vertices", g.vertices}, {"faces", g.faces}});
    return groups;
}

nlohmann::json vector_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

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
            text += (i == first ? " (" : ", ") + std::string(fields[i]) + " " +
                    std::to_string(e[i]);
        if (n > (edge ? 2u : 1u))
            text += ")";
    }
    if (f.count > f.examples.size())
        text += "; …";
    return text;
}

std::string bounds_text(const MeshReport& report)
{
    using options::format_number;
    const auto vector = [](const Vec3& v) {
        return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " +
               format_number(v.z()) + "]";
    };
    return vector(report.scale.box_min) + " to " + vector(report.scale.box_max) + ", diagonal " +
           format_number(report.scale.diagonal());
}

bool check_fails(const MeshReport& report, const CheckOptions& options)
{
    for (const Finding& f : report.findings)
        if (f.severity == Severity::Error || (options.strict && f.severity == Severity::Warning))
            return true;
    return false;
}

nlohmann::json check_json(const std::string& input, const MeshFile& file, const MeshReport& report,
                          const CheckOptions& options)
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
    return {
        {"input", input},
        {"vertices", report.vertices},
        {"file_vertices", report.file_vertices},
        {"faces", report.faces},
        {"edges", report.edges},
        {"components", report.components},
        {"file_components", report.file_components},
        {"boundary_loops", report.boundary_loops},
        {"bounding_box",
         {{"min", vector_json(report.scale.box_min)}, {"max", vector_json(report.scale.box_max)}}},
        {"groups", groups_json(report)},
        {"deformable", report.deformable()},
        {"passed", !check_fails(report, options)},
        {"notices", file.notices},
        {"findings", findings},
    };
}

std::string check_text(const std::string& input, const MeshFile& file, const MeshReport& report,
                       const CheckOptions& options)
{
    std::ostringstream out;
    out << "mesh     " << input << ": " << report.vertices << " vertices";
    if (report.vertices != report.file_vertices)
        out << " (" << report.file_vertices << " in the file)";
    out << ", " << report.faces << " faces, " << report.edges << " edges, " << report.components
        << " component(s)";
    if (report.file_components != report.components)
        out << " (" << report.file_components << " in the file)";
    out << ", " << report.boundary_loops << " boundary loop(s)\n";
    out << "bounds   " << bounds_text(report) << '\n';
    for (const GroupSummary& g : report.groups)
        out << "group    " << printable(g.name) << ": " << g.vertices << " vertices, " << g.faces
            << " faces\n";
    for (const auto& notice : file.notices)
        out << "read     " << notice << '\n';
    for (const Finding& f : report.findings)
    {
        std::string severity(to_string(f.severity));
        severity.resize(8, ' ');
        out << severity << ' ' << to_string(f.kind) << ": " << f.message << example_text(f) << '\n';
    }
    const bool failed = check_fails(report, options);
    out << "result   "
        << (report.deformable() ? "deformable" : "not deformable: deform refuses it")
        << (failed && report.deformable() ? " (failed: --strict and warnings)" : "") << '\n';
    return out.str();
}

}  // namespace lapdeform::report
