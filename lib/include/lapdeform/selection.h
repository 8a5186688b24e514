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
#include <vector>
#include <variant>

namespace lapdeform {

/// The vertices of a named OBJ group.
struct GroupSelection
{
    std::string name;
};

/// Vertex indices listed in a file: by its extension (any case), a libigl `.dmat` column
/// (`read_dmat_ids`), or otherwise a plain list (`read_vertex_ids`). A `.sel` file is refused
/// here: it gives three sets at once (`read_sel_file`).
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

/// The coordinate a slab along `axis` measures in `mesh`: 0, 1 or 2 for x, y or z; for
/// `SlabAxis::Longest`, the longest side of the mesh's bounding box, the first of x, y, z on a
/// tie (0 for a mesh without vertices).
int slab_coordinate(SlabAxis axis, const Mesh& mesh);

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

/// Reads a libigl ASCII `.dmat` matrix of vertex ids: a header line `COLS ROWS`, then the
/// ROWS values one per line (column-major, so one column is one id a line). Lines starting
/// with `#` are skipped; each value is a non-negative integer (written `12` or `12.0`).
/// \param source     name used in messages (the file name)
/// \param n_vertices indices must be below this
/// \return the indices, sorted and without repeats
/// \throw InvalidInput naming `source` and the line when the header is not two non-negative
///        integers, has other than one column (`0 0`, libigl's binary header, included), when a
///        value is not a vertex index or out of range, or when there are more or fewer values
///        than the header's ROWS.
VertexIndices read_dmat_ids(std::istream& in, std::string_view source, std::size_t n_vertices);

/// The three sets of a `.sel` file.
struct SelRoles
{
    VertexIndices handle;  ///< the vertices marked 2: moved by the edit
    VertexIndices fixed;   ///< the vertices marked 0: stay at rest
    VertexIndices roi;     ///< the vertices marked 1 or 2: the region that may move
};

/// Reads a `.sel` file, the selection format of the deformation benchmark of Botsch and
/// Sorkine ("On linear variational surface deformation methods", 2008) that CGAL's
/// Surface_mesh_deformation example `deform_mesh_for_botsch08_format_sre_arap` reads: one
/// value per vertex, in the mesh's vertex order, each alone on its line: 0 for a fixed vertex
/// (outside the region of interest), 1 for a free vertex of the region, 2 for a handle
/// (control) vertex, which CGAL also puts in the region. Lines starting with `#` are comments;
/// blank lines are skipped.
/// \param source     name used in messages (the file name)
/// \param n_vertices the mesh's vertex count: the file must give exactly this many values
/// \return the sets, each sorted
/// \throw InvalidInput naming `source` and the line when a line holds anything but one of 0,
///        1, 2, when the file has more or fewer values than `n_vertices`, or when no vertex
///        is marked 2.
SelRoles read_sel(std::istream& in, std::string_view source, std::size_t n_vertices);

/// `read_sel` of the file `path`. \throw IoError when it cannot be opened; as `read_sel`.
SelRoles read_sel_file(const std::filesystem::path& path, std::size_t n_vertices);

/// The sorted vertices a selection picks in `mesh`.
/// \throw InvalidInput when the selection matches no vertex, the group does not exist (the
///        message lists the groups), an ids file is a `.sel`, or as `read_vertex_ids` and
///        `read_dmat_ids`; IoError when an ids file cannot be opened.
VertexIndices select_vertices(const Selection& selection, const Mesh& mesh,
                              const FaceGroups& groups = {});

/// `select_vertices(parse_selection(spec), mesh, groups)`, with `spec` named in errors.
VertexIndices select_vertices(std::string_view spec, const Mesh& mesh, const FaceGroups& groups = {});

/// The sorted union of what every selection of `specs` picks (as the driver's repeated
/// `--handle A --handle B` means); empty for no selection.
/// \throw as `select_vertices` does for the first selection that fails.
VertexIndices select_union(const std::vector<std::string>& specs, const Mesh& mesh,
                           const FaceGroups& groups = {});

}  // namespace lapdeform
