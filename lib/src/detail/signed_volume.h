#pragma once
// The signed volume of a set of triangles, formed near them rather than at the origin.

#include <lapdeform/bvh.h>
#include <lapdeform/types.h>

#include <vector>

namespace lapdeform::detail {

/// Six times the signed volume Σ_f p0 · (p1 × p2) of `triangles` (row indices into `x`). With
/// p = p' + c for the first corner c, each term is p0' · (p1' × p2') + c · N_f,
/// N_f = (p1 − p0) × (p2 − p0): the sum is the same for any c, but the products are of
/// coordinates about the surface, so a surface far from the origin keeps its digits. c · ΣN_f
/// vanishes for a closed surface and keeps an open one's value the cone from the origin.
/// \return 0 for no triangle
double six_signed_volume(const Positions& x, const std::vector<Triangle>& triangles);

}  // namespace lapdeform::detail
