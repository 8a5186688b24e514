#pragma once
// The normal equations of a deformation session restricted to its unknowns: the held points
// eliminated (docs/method.md#constraints), and the check that the rest is not singular.

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>
#include <lapdeform/types.h>

#include <Eigen/Sparse>

#include <string>
#include <utility>
#include <vector>

namespace lapdeform::detail {

/// The principal submatrix of the unknowns, with its diagonal always stored (constraint weights
/// are added there), and the coupling block (KᵀK)_UH.
struct Blocks
{
    Eigen::SparseMatrix<double> unknown;   ///< |U| × |U|
    Eigen::SparseMatrix<double> coupling;  ///< |U| × |H|

    // Eigen 3.4's SparseMatrix has no move, so the defaults would copy both blocks; these swap.
    // (The constructor is not noexcept: an empty SparseMatrix allocates its column starts.)
    Blocks() = default;
    Blocks(Blocks&& other) { *this = std::move(other); }
    Blocks& operator=(Blocks&& other) noexcept
    {
        unknown.swap(other.unknown);
        coupling.swap(other.coupling);
        return *this;
    }
};

/// Splits KᵀK (#P × #P, compressed, rows ascending) into the unknowns' block and their coupling
/// to the held points, column by column without triplets.
/// \param unknown_index per point: its row among the unknowns, or −1 if held
/// \param unknowns      the unknown points, ascending
/// \param held          the held points, ascending
Blocks split_blocks(const Eigen::SparseMatrix<double>& KtK, const std::vector<int>& unknown_index,
                    const VertexIndices& unknowns, const VertexIndices& held);

/// Checks that every connected part of K's graph (two points coupled by a row of K with non-zero
/// entries for both) holds a constrained point: otherwise the system is singular on that part.
/// \param K           the energy's operator, rows × #P
/// \param constrained per point: whether a constraint term or a held position fixes it
/// \throw InvalidInput naming how many parts are free and a vertex of one
void check_every_part_constrained(const Eigen::SparseMatrix<double>& K,
                                  const std::vector<char>& constrained);

/// A factorisation failure in the mesh's terms: the vertex, and what makes LᵀL + C lose
/// definiteness once every connected part is constrained (LᵀL is a Gram matrix, so only a
/// non-constant null vector of L, or round-off, can).
/// \param e         the solver's failure, whose column is an index into `unknowns`
/// \param unknowns  the unknown points, ascending
/// \param laplacian the session's surface Laplacian, with its counts of negative weights and
///                  degenerate triangles
/// \param options   the session's options (their constraint weights)
/// \return the message of the `SolverError` that `Deformer::set_constraints` throws
std::string explain_failure(const SolverError& e, const VertexIndices& unknowns,
                            const LaplacianMatrix& laplacian, const DeformationOptions& options);

/// The option changes that shrink a system whose factor does not fit, for `TooLargeError`:
/// hard constraints (eliminated, when soft), a (smaller) region of interest, and for the
/// volumetric method the graph's edge energy (when the Laplacian's) and fewer shell vertices.
std::vector<OptionChange> shrinking_changes(const DeformationOptions& options);

}  // namespace lapdeform::detail
