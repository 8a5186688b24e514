// libFuzzer target: load → validate → deform, the driver's whole path, on small OBJ inputs. The
// first byte picks the weights, the solver and the interpolation; the rest is the OBJ file.
// Contract: a clean lapdeform::Error or finite positions, never NaN, never a crash.

#include "fuzz_file.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/validation.h>

#include <cstdlib>

namespace {

lapdeform::fuzz::Cleanup cleanup;

// Small inputs only: a solve is superlinear, and small meshes already reach every branch.
constexpr std::size_t kMaxBytes = 4096;
constexpr std::size_t kMaxVertices = 300;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace lapdeform;
    if (size < 1 || size > kMaxBytes)
        return -1;
    const std::uint8_t choice = data[0];
    try
    {
        const MeshFile file = read_mesh(fuzz::write_input(data + 1, size - 1, ".obj"));
        const Mesh& mesh = file.mesh;
        const int n = static_cast<int>(mesh.n_vertices());
        if (static_cast<std::size_t>(n) > kMaxVertices)
            return -1;
        if (!validate_mesh(file).deformable())
            return 0;

        DeformationOptions options;
        options.laplacian.weighting = static_cast<Weighting>(choice % 3);
        options.solver = (choice & 4) ? SolverKind::LU : SolverKind::Cholesky;
        options.interpolation = (choice & 8) ? Interpolation::MatrixBlend : Interpolation::Slerp;
        options.laplacian.clamp_negative = (choice & 16) != 0;
        Deformer deformer(mesh, options);
        // Handle: vertex 0; fixed: the last vertex when there are two or more.
        const VertexIndices handle = {0};
        const VertexIndices fixed = n > 1 ? VertexIndices{n - 1} : VertexIndices{};
        deformer.set_constraints(handle, fixed);
        const Positions x = deformer.deform(
            HandleTransform::rotation_about({0, 0, 1}, 30.0, point(mesh, Mesh::VertexHandle(0)),
                                            {0.5, 0.0, 0.0}));
        if (x.rows() != n || !x.allFinite())
            std::abort();  // NaN must come out as SolverError, never as positions
    }
    catch (const Error&)
    {
    }
    return 0;
}
