#pragma once
// The checks of `DeformationOptions` that a session also makes on its own (deformation.cpp).

namespace lapdeform::detail {

/// Checks the rotation refinement's two fields (`DeformationOptions::rotation_iterations`,
/// `rotation_tolerance`).
/// \throw InvalidOption with field "rotation_iterations" when `iterations` < 0, or
///        "rotation_tolerance" when `tolerance` is negative or not finite
void check_refinement(int iterations, double tolerance);

}  // namespace lapdeform::detail
