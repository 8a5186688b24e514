#pragma once
/// \file deformation.h
/// Laplacian surface deformation (METHOD.md §1 and §2): the Laplacian, strength-field, transform
/// and solver modules composed into an interactive session.
///
/// The energy, for positions x (#V × 3), Laplacian L, rest coordinates δ = L·P, per-vertex
/// transforms T_i, handle H with targets q, fixed set F at rest:
///
///     E(x) = Σ_i ‖(L x)_i − T_i δ_i‖² + w_H Σ_{i∈H} ‖x_i − q_i‖² + w_F Σ_{i∈F} ‖x_i − p_i‖²
///
/// Its minimiser solves (LᵀL + C) x = Lᵀ δ' + C q, C the diagonal of constraint weights. The
/// matrix depends on the mesh, the weights and which vertices are constrained, so it is factored
/// once per constraint set; every pose is then a right-hand side and a back-substitution.

#include <lapdeform/laplacian.h>
#include <lapdeform/solver.h>
#include <lapdeform/strength_field.h>
#include <lapdeform/transform.h>
#include <lapdeform/types.h>

#include <memory>
#include <vector>

namespace lapdeform {

/// Options of a deformation. The defaults are the paper's choices; `report()` gives the
/// reproduction report's system exactly.
struct DeformationOptions
{
    LaplacianOptions laplacian;  ///< default: cotangent, row-normalised, unclamped, degenerate
                                 ///< triangles skipped
    StrengthOptions strength;    ///< default: geodesic distance, smoothstep falloff
    Interpolation interpolation = Interpolation::Slerp;  ///< default: slerp
    SolverKind solver = SolverKind::Cholesky;            ///< default: sparse Cholesky
    double handle_weight = 1.0;  ///< w_H ∈ [1e-8, 1e8], soft-constraint weight of the handle;
                                 ///< default 1 (the report)
    double fixed_weight = 1.0;   ///< w_F ∈ [1e-8, 1e8], soft-constraint weight of the fixed set;
                                 ///< default 1

    /// The report's system: uniform row-normalised weights, hop distance, linear falloff,
    /// matrix blend, LU, handle weight 1.
    static DeformationOptions report();
};

/// An interactive Laplacian deformation session.
///
///     Deformer deformer(mesh, options);            // assembles L and δ, analyses the pattern
///     deformer.set_constraints(head, {});          // strength field, factorisation
///     Positions x = deformer.deform(HandleTransform::rotation_about({1, 0, 0}, 15));  // per pose
///
/// Vertices with an all-zero Laplacian row (isolated vertices; vertices whose every triangle is
/// degenerate) keep their rest position.
class Deformer
{
  public:
    /// Copies the mesh (its connectivity and rest positions serve every later strength field).
    /// \throw InvalidInput when the mesh has no vertex, a weight is out of range, or as
    ///        `laplacian_matrix` does.
    explicit Deformer(const Mesh& mesh, const DeformationOptions& options = {});
    ~Deformer();
    Deformer(Deformer&&) noexcept;
    Deformer& operator=(Deformer&&) noexcept;

    /// Sets the handle and fixed sets: computes the handle's strength field and factors the
    /// system. The only call that factorises.
    /// \throw InvalidInput when the handle is empty, an index is out of range or repeated, the
    ///        sets overlap, or a connected part of the mesh has no constrained vertex (the system
    ///        would be singular).
    /// \throw SolverError when the factorisation fails; the session then has no constraints
    ///        until the next successful call.
    void set_constraints(const VertexIndices& handle, const VertexIndices& fixed = {});

    /// The deformed positions for a handle transform: T_i from the strength field and
    /// `options.interpolation`, q_i = transform.apply(p_i) on the handle, the fixed set at rest.
    /// \return #V × 3 positions
    /// \throw InvalidInput when no `set_constraints` call has succeeded.
    Positions deform(const HandleTransform& transform) const;

    /// The general solve: any per-vertex transforms and any targets.
    /// \param transforms     #V linear maps T_i applied to δ_i
    /// \param handle_targets |H| × 3 targets, in the order of `handle()`
    /// \param fixed_targets  |F| × 3 targets, in the order of `fixed()`
    /// \return #V × 3 positions
    /// \throw InvalidInput on sizes that do not match, or before constraints are set.
    Positions deform(const std::vector<Mat3>& transforms, const Positions& handle_targets,
                     const Positions& fixed_targets) const;

    const DeformationOptions& options() const;      ///< as given to the constructor
    const LaplacianMatrix& laplacian() const;       ///< L and what its assembly met
    const Positions& rest_positions() const;        ///< P, #V × 3
    const Positions& laplacian_coordinates() const; ///< δ = L·P, #V × 3
    const VertexIndices& handle() const;            ///< the current handle (empty before constraints)
    const VertexIndices& fixed() const;             ///< the current fixed set
    const StrengthField& strength() const;          ///< the current handle's strength field

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One-off deformation: a `Deformer` built, constrained and posed once.
/// \throw as `Deformer` does.
Positions deform(const Mesh& mesh, const VertexIndices& handle, const VertexIndices& fixed,
                 const HandleTransform& transform, const DeformationOptions& options = {});

}  // namespace lapdeform
