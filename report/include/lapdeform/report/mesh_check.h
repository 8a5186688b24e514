#pragma once
/// \file mesh_check.h
/// What `validate_mesh` found, as `lapdeform check` prints it: text lines for a reader and a
/// JSON record, both from the mesh as read (its notices) and its `MeshReport`.

#include <lapdeform/mesh_io.h>
#include <lapdeform/validation.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lapdeform::report {

/// Options of the check's verdict.
struct CheckOptions
{
    bool strict = false;  ///< a warning fails the check as an error does; default false
};

/// What each index of an example of `kind` means, in the order `FindingKind` documents:
/// "vertex", "face", "earlier_vertex", "faces", "fans", …; an edge is "vertex", "vertex".
/// Empty for `EmptyMesh`, whose findings have no examples.
std::vector<const char*> example_fields(FindingKind kind);

/// One example of a finding of `kind` as JSON: an edge as its two vertices ([4, 9]), an edge
/// with a count as {"vertices": [4, 9], "faces": 3}, any other as an object of its fields
/// ({"face": 4, "earlier_face": 1}). Indices past the kind's fields are left out.
/// \pre an edge's example holds its two vertices (and, for `NonManifoldEdges`, the count)
nlohmann::json example_json(FindingKind kind, const std::vector<int>& example);

/// The examples of `finding` as the end of its line: " — e.g. face 4 (earlier_face 1);
/// edge 5-9 (faces 3)", with "; …" when it counts more than it lists; "" without examples.
std::string example_text(const Finding& finding);

/// The bounding box as "[-1, -0.5, 0] to [1, 0.5, 2], diagonal 2.45" (`format_number`'s digits).
std::string bounds_text(const MeshReport& report);

/// \return true when `report` has an error finding, or with `options.strict` a warning.
bool check_fails(const MeshReport& report, const CheckOptions& options = {});

/// The check's JSON record: input, the counts (vertices, file_vertices, faces, edges,
/// components, file_components, boundary_loops), bounding_box {min, max}, groups (name,
/// vertices, faces), deformable, passed (not `check_fails`), the reader's notices and the
/// findings (kind, severity, count, message, examples as `example_json`).
/// \param input the mesh's name as the user gave it
/// \param file  the mesh as read, for its notices
nlohmann::json check_json(const std::string& input, const MeshFile& file, const MeshReport& report,
                          const CheckOptions& options = {});

/// The check as text, one line per item, each ending in '\n' and led by a column of 8
/// characters and a space: "mesh" (the counts, with the file's where they differ), "bounds",
/// one "group" per face group, one "read" per notice, one line per finding led by its severity
/// (kind, message, `example_text`), and "result" (deformable or not, and whether --strict
/// failed it).
/// \param input, file as for `check_json`
std::string check_text(const std::string& input, const MeshFile& file, const MeshReport& report,
                       const CheckOptions& options = {});

}  // namespace lapdeform::report
