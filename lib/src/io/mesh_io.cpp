// read_mesh and write_mesh: the format chosen by the extension, the work done in io/*.cpp.

#include "atomic_file.h"
#include "formats.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <algorithm>
#include <cmath>

namespace lapdeform {

using io::fail;
using io::lower;

VertexIndices FaceGroups::vertices(const Mesh& mesh, std::string_view name) const
{
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
    {
        std::string message = "no group " + quote(name);
        if (names.empty())
            message += "; there are no groups";
        else
        {
            constexpr std::size_t listed = 30;
            message += "; the groups are ";
            for (std::size_t k = 0; k < std::min(names.size(), listed); ++k)
            {
                if (k > 0)
                    message += ", ";
                message += printable(names[k]);
            }
            if (names.size() > listed)
                message += " and " + std::to_string(names.size() - listed) + " more";
        }
        throw InvalidInput(message);
    }
    if (of_face.size() != mesh.n_faces())
        throw InvalidInput("the face groups' of_face has " + std::to_string(of_face.size()) +
                           " entries for " + std::to_string(mesh.n_faces()) + " faces");

    const int group = static_cast<int>(it - names.begin());
    VertexIndices result;
    for (const auto f : mesh.faces())
        if (of_face[static_cast<std::size_t>(f.idx())] == group)
            for (const auto v : mesh.fv_range(f))
                result.push_back(v.idx());
    std::sort(result.begin(), result.end());
    result.erase(std::unique(result.begin(), result.end()), result.end());
    return result;
}

bool has_mesh_extension(const std::filesystem::path& path)
{
    const std::string extension = lower(path.extension().string());
    return extension == ".obj" || extension == ".off" || extension == ".ply" || extension == ".stl";
}

MeshFile read_mesh(const std::filesystem::path& path, const ReadOptions& options)
{
    const std::string name = printable(path.string());
    const std::string extension = lower(path.extension().string());
    // The parsers add the vertices to the mesh at once (a Mesh cannot be moved, only copied);
    // the file's text is released before the faces are added.
    MeshFile result;
    io::RawFaces faces;
    if (extension == ".obj")
        faces = io::parse_obj(name, io::FileText(path, name).view(), result);
    else if (extension == ".off")
        faces = io::parse_off(name, io::FileText(path, name).view(), result.mesh);
    else if (extension == ".ply")
        faces = io::parse_ply(name, io::FileText(path, name).view(), result);
    else if (extension == ".stl")
        faces = io::parse_stl(name, io::FileText(path, name).view(), result.mesh);
    else
        fail(name, "unknown extension " + quote(path.extension().string()) +
                       " (expected .obj, .off, .ply or .stl)");
    io::add_faces(name, faces, options, result);
    for (const int original : result.split_from)
    {
        const auto k = static_cast<std::size_t>(original);
        if (!result.quality.empty())
            result.quality.push_back(result.quality[k]);
        if (!result.ply.vertex_records.empty())
            result.ply.vertex_records.push_back(result.ply.vertex_records[k]);
    }
    return result;
}

namespace {

void write_mesh_as(const std::filesystem::path& path, const Mesh& mesh, const FaceGroups& groups,
                   const ObjAttributes& obj, const PlyAttributes& ply)
{
    const std::string name = printable(path.string());
    const std::string extension = lower(path.extension().string());
    if (!has_mesh_extension(path))
        fail(name, "cannot write: unknown extension " + quote(path.extension().string()) +
                       " (expected .obj, .off, .ply or .stl)");
    if (extension == ".obj")
    {
        io::check_groups(mesh, groups, name);
        io::check_obj_attributes(mesh, obj, name);
    }
    if (extension == ".ply")
        io::check_ply_attributes(mesh, ply, name);
    io::write_file_atomically(path, name,
                              [&](std::ostream& stream)
                              {
                                  io::Output out(stream, name);
                                  if (extension == ".obj")
                                      io::write_obj(out, mesh, groups, obj, name);
                                  else if (extension == ".off")
                                      io::write_off(out, mesh, name);
                                  else if (extension == ".ply")
                                      io::write_ply(out, mesh, name, {}, ply);
                                  else
                                      io::write_stl(out, mesh, name);
                                  out.drain();
                              });
}

}  // namespace

void write_mesh(const std::filesystem::path& path, const Mesh& mesh, const FaceGroups& groups)
{
    write_mesh_as(path, mesh, groups, {}, {});
}

void write_mesh(const std::filesystem::path& path, const Mesh& mesh, const MeshFile& source)
{
    write_mesh_as(path, mesh, source.groups, source.obj, source.ply);
}

void write_mesh_with_field(const std::filesystem::path& path, const Mesh& mesh,
                           const VertexField& field)
{
    const std::string name = printable(path.string());
    if (lower(path.extension().string()) != ".ply")
        fail(name, "cannot write: vertex fields are written as PLY (expected .ply)");
    const std::size_t n = mesh.n_vertices();
    if ((!field.quality.empty() && field.quality.size() != n) ||
        (!field.color.empty() && field.color.size() != n))
        throw InvalidInput(name + ": cannot write: the vertex field has " +
                           std::to_string(std::max(field.quality.size(), field.color.size())) +
                           " values for " + std::to_string(n) + " vertices");
    for (std::size_t k = 0; k < field.quality.size(); ++k)
        if (!std::isfinite(field.quality[k]))
            throw InvalidInput(name + ": cannot write: the quality of vertex " + std::to_string(k) +
                               " is not finite");
    io::write_file_atomically(path, name,
                              [&](std::ostream& stream)
                              {
                                  io::Output out(stream, name);
                                  io::write_ply(out, mesh, name, field);
                                  out.drain();
                              });
}

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write)
{
    io::write_file_atomically(path, printable(path.string()), write);
}

}  // namespace lapdeform
