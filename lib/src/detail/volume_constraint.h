#pragma once
// The volume constraint of a deformation session (`DeformationOptions::preserve_volume`).

#include <lapdeform/predicates.h>
#include <lapdeform/solver.h>
#include <lapdeform/types.h>

#include <Eigen/Sparse>

#include <vector>

namespace lapdeform::detail {

/// Holds each connected part's enclosed volume at its rest value: the minimiser of the
/// session's energy under one volume equality per part, reached from the unconstrained solution
/// x* by steps x = x* + μ_c M⁻¹∇(6 V_c) (docs/method.md#volume-constraint). The parts are those of the energy's
/// graph joined by the mesh's edges; each part's volume is measured from the centre of its rest
/// vertices, so that far-off coordinates do not cancel to round-off.
class VolumeConstraint
{
  public:
    /// The parts, their centres and their rest volumes.
    /// \param KtK     the energy's normal matrix over the points (#P × #P): its pattern couples them
    /// \param mesh    the surface, closed (`validate` refuses one with a boundary)
    /// \param rest    #P × 3 rest positions: the mesh's vertices first
    /// \param vertices #V, the mesh's vertices among the points
    VolumeConstraint(const Eigen::SparseMatrix<double>& KtK, const Mesh& mesh, const Positions& rest,
                     Eigen::Index vertices);

    /// The constrained minimiser from the unconstrained solution `x_star` (one row per point of
    /// `unknown_index`, #P × 3 or its first rows), moving only the unknowns.
    /// \param unknown_index per point: its row among the unknowns of `solver`, or −1 if held
    /// \param unknowns      how many unknowns `solver` solves for
    /// \param solver        factorised for the session's system M over the unknowns
    /// \param diagonal      the rest vertices' bounding-box diagonal: the unit of the stopping step
    /// \param solves        incremented by each back-substitution
    /// \return `x_star` itself where there is nothing to move or hold, or it is not finite
    /// \throw SolverError when a part's cubic has no real root or a non-finite coefficient, or the
    ///        iteration does not converge
    Positions hold(const Positions& x_star, const std::vector<int>& unknown_index,
                   Eigen::Index unknowns, const LinearSolver& solver, double diagonal,
                   int& solves) const;

  private:
    std::vector<Triangle> triangles_;  // the mesh's, as vertex indices
    std::vector<int> triangle_part_;
    std::vector<int> point_part_;  // per point: its part, or -1 if it has no triangle
    std::vector<Vec3> part_centre_;
    Eigen::VectorXd rest_volume_;  // per part: 6 V_c(P)
};

}  // namespace lapdeform::detail
