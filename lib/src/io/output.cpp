#include "output.h"

#include <lapdeform/errors.h>

#include <cerrno>
#include <cmath>
#include <iterator>
#include <system_error>

namespace lapdeform::io {

void fail_writing(const std::string& name)
{
    const int error = errno;
    throw IoError(name + ": cannot write: " +
                  (error != 0 ? std::generic_category().message(error)
                              : std::string("the output stream failed")));
}

Mesh::Point finite_point(const Mesh& mesh, std::size_t k, const std::string& name)
{
    const Mesh::Point& p = mesh.point(Mesh::VertexHandle(static_cast<int>(k)));
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw IoError(name + ": cannot write: vertex " + std::to_string(k) +
                      " has a non-finite coordinate");
    return p;
}

std::size_t count_faces(const Mesh& mesh)
{
    const auto faces = mesh.faces();
    return static_cast<std::size_t>(std::distance(faces.begin(), faces.end()));
}

void ascii_point(Output& out, const Mesh::Point& p)
{
    out.number(p[0]);
    out.text(" ");
    out.number(p[1]);
    out.text(" ");
    out.number(p[2]);
    out.text("\n");
}

void ascii_face(Output& out, const Mesh& mesh, Mesh::FaceHandle f, int base)
{
    for (const auto v : mesh.fv_range(f))
    {
        out.text(" ");
        out.number(v.idx() + base);
    }
    out.text("\n");
}

}  // namespace lapdeform::io
