#pragma once
// The local step of a deformation session's rotation refinement
// (`DeformationOptions::rotation_iterations`, docs/method.md#rotation-refinement).

#include <lapdeform/transform.h>
#include <lapdeform/types.h>
#include <lapdeform/volumetric_graph.h>

#include <Eigen/Sparse>

#include <vector>

namespace lapdeform::detail {

/// The weights of the local step over a session's points, and the local step itself; the
/// session solves the global step with its own factor.
class RotationRefinement
{
  public:
    /// The weights: the positive off-diagonal weights −M(i, j) of each operator M's row i,
    /// scaled to sum 1, summed over the surface Laplacian and, for the volumetric method, the
    /// graph Laplacian.
    /// \param L         the surface Laplacian, #V × #V
    /// \param graph     the volumetric method's graph, or null for the surface method
    /// \param weighting the graph Laplacian's weighting
    RotationRefinement(const Eigen::SparseMatrix<double>& L, const VolumetricGraph* graph,
                       GraphWeighting weighting);

    /// The local step: per point p with anchor a (p itself for a vertex, `VolumetricGraph::anchor`
    /// for a graph point), T_p = scale[a]·R_p for the rotation R_p of
    /// `fit_rotations` that maps p's rest neighbourhood onto x's, or initial[a] for a point the
    /// fit cannot see (no positive weight).
    /// \param rest    #P × 3 rest positions
    /// \param x       #P × 3 current positions
    /// \param initial one transform per vertex
    /// \param scale   one isotropic scale per vertex
    /// \return #P transforms
    std::vector<Mat3> local_step(const Positions& rest, const Positions& x,
                                 const std::vector<Mat3>& initial, const std::vector<double>& scale) const;

  private:
    RotationWeights weights_;
    std::vector<char> unweighted_;  // per point: no positive weight
    std::vector<int> anchor_;       // per point: the vertex whose transform it takes
};

}  // namespace lapdeform::detail
