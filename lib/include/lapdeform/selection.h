#pragma once
/// \file selection.h
/// Vertex selections as the driver spells them: `group:NAME`, `ids:FILE`, `sphere:X,Y,Z,R`,
/// `box:X0,Y0,Z0,X1,Y1,Z1`, `slab:AXIS,T0,T1` and `all`.

#include <lapdeform/mesh_io.h>
#include <lapdeform/types.h>

#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <variant>

namespace lapdeform {

/// The vertices of a named OBJ group.
struct GroupSelection
{
    std::string name;
};

/// Vertex indices listed in a file (see `read_vertex_ids`).
struct IdsSelection
{
    std::filesystem::path file;
};

/// The vertices within distance `radius` of `center` (boundary included).
struct SphereSelection
{
    Vec3 center;
    double radius;
};

/// The vertices in the axis-aligned box [lower, upper] (boundary included).
struct BoxSelection
{
    Vec3 lower;
    Vec3 upper;
};

/// The axis of a slab: a coordinate axis, or the longest axis of the mesh's bounding box.
enum class SlabAxis
{
    X,
    Y,
    Z,
    Longest  ///< the bounding box's longest side; on a tie, the first of x, y, z
};

/// The vertices whose coordinate along `axis` lies in the fraction [lower, upper] of the mesh's
/// bounding box along it (boundary included): with the box spanning [m, M] along the axis,
/// (1 − lower)·m + lower·M ≤ p ≤ (1 − upper)·m + upper·M. Size-independent, so one spec serves
/// every mesh: `slab:longest,0.9,1` is the top tenth of the longest axis, `slab:longest,0,0.1`
/// the bottom tenth. Fractions 0 and 1 are the box's faces exactly.
struct SlabSelection
{
    SlabAxis axis;
    double lower;  ///< in [0, 1]
    double upper;  ///< in [lower, 1]
};

/// Every vertex.
struct AllSelection
{
};

/// A parsed selection.
using Selection = std::variant<GroupSelection, IdsSelection, SphereSelection, BoxSelection,
                               SlabSelection, AllSelection>;

/// Parses a selection spec.
/// \throw InvalidInput naming `spec` when its kind is unknown or a number is malformed or not
///        finite, a radius is negative, a box is inverted, a slab's axis is not x, y, z or
///        longest, or its fractions are outside [0, 1] or inverted.
Selection parse_selection(std::string_view spec);

/// Reads 0-based vertex indices separated by white space; `#` starts a comment that runs to
/// the end of the line.
/// \param source     name used in messages (the file name)
/// \param n_vertices indices must be below this
/// \return the indices, sorted and without repeats
/// \throw InvalidInput naming `source` and the line on a token that is not a non-negative
///        integer or an index out of range.
VertexIndices read_vertex_ids(std::istream& in, std::string_view source, std::size_t n_vertices);

/// The sorted vertices a selection picks in `mesh`.
/// \throw InvalidInput when the selection matches no vertex, the group does not exist (the
///        message lists the groups), or as `read_vertex_ids`; IoError when an ids file cannot
///        be opened.
VertexIndices select_vertices(const Selection& selection, const Mesh& mesh,
                              const FaceGroups& groups = {});

/// `select_vertices(parse_selection(spec), mesh, groups)`, with `spec` named in errors.
VertexIndices select_vertices(std::string_view spec, const Mesh& mesh, const FaceGroups& groups = {});

}  // namespace lapdeform
