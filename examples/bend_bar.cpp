// Bend a bar by 90° in three poses on one factorisation (the README's library example).
#include <lapdeform/deformation.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/selection.h>
#include <lapdeform/shapes.h>

#include <string>

int main()
{
    using namespace lapdeform;
    const Shape bar = make_bar(10.0, 1.0);  // closed bar along +x; groups left_end, right_end
    const VertexIndices tip = select_vertices("box:9,-1,-1,10,1,1", bar.mesh);
    const VertexIndices base = select_vertices("group:left_end", bar.mesh, bar.groups);

    DeformationOptions options;              // cotangent, geodesic, smoothstep, slerp, Cholesky
    options.strength.falloff.kind = FalloffKind::Linear;  // or DeformationOptions::report()
    Deformer deformer(bar.mesh, options);    // assembles L and δ
    deformer.set_constraints(tip, base);     // strength field and factorisation, once

    Mesh bent = bar.mesh;
    for (int degrees : {30, 60, 90})         // each pose is one back-substitution
    {
        set_positions(bent, deformer.deform(HandleTransform::rotation_about({0, 0, 1}, degrees, {10, 0, 0})));
        write_mesh("bar_" + std::to_string(degrees) + ".obj", bent, bar.groups);
    }
}
