#pragma once
/// \file deformation.h
/// Laplacian surface deformation (docs/method.md#surface-energy): the Laplacian, strength-field,
/// transform and solver modules composed into an interactive session.
///
/// The surface energy, for positions x (#V × 3), Laplacian L, rest coordinates δ = L·P, per-vertex
/// transforms T_i, handle H with targets q, fixed set F at rest:
///
///     E(x) = Σ_i ‖(L x)_i − T_i δ_i‖² + w_H Σ_{i∈H} ‖x_i − q_i‖² + w_F Σ_{i∈F} ‖x_i − p_i‖²
///
/// Its minimiser solves (LᵀL + C) x = Lᵀ δ' + C q, C the diagonal of constraint weights. With
/// hard constraints (and outside a region of interest) the held vertices are eliminated instead
/// (docs/method.md#constraints): the unknowns U solve
///
///     (LᵀL)_UU x_U = (Lᵀ δ')_U − (LᵀL)_UH x_H.
///
/// The matrix depends on the mesh, the weights and which vertices are constrained, so it is
/// factored once per constraint set; a pose is then a right-hand side and a back-substitution
/// — or, for the matrix blend, a fixed linear combination of four solutions precomputed with
/// the factor (see `Deformer::deform`, docs/method.md#poses). The volumetric method stacks the
/// graph's rows √α·L_G under L: the unknowns are then the graph's points, of which the surface
/// vertices are the output (docs/method.md#graph-energy).
///
/// The transforms T_i are explicit (interpolated from the handle's), as in the paper. Where the
/// shape the solve produces turns differently from what the strength field prescribes (a twist,
/// a limb raised far from its fixed part), `DeformationOptions::rotation_iterations` refines
/// them by the local/global scheme of Sorkine & Alexa ("As-Rigid-As-Possible Surface Modeling",
/// SGP 2007) and Lipman et al. ("Differential Coordinates for Interactive Mesh Editing", SMI
/// 2004) applied to this energy: a local step fits each point's rotation to its one-ring in the
/// current solution (`fit_rotations`), a global step solves again with those rotations — a
/// back-substitution with the same factor (docs/method.md#rotation-refinement).
/// `DeformationOptions::preserve_volume` makes every solve the minimiser of E under the rest
/// volume of each part, by back-substitutions with the same factor too
/// (docs/method.md#volume-constraint).

#include <lapdeform/laplacian.h>
#include <lapdeform/progress.h>
#include <lapdeform/solver.h>
#include <lapdeform/strength_field.h>
#include <lapdeform/transform.h>
#include <lapdeform/types.h>
#include <lapdeform/volumetric_graph.h>

#include <memory>
#include <optional>
#include <vector>

namespace lapdeform {

/// The energy a deformation minimises.
enum class Method
{
    Surface,     ///< the surface Laplacian term alone (the report's); the default
    Volumetric,  ///< the Volumetric Graph Laplacian (docs/method.md#volumetric-graph): the
                 ///< surface term plus α Σ_{i∈G} ‖(L_G x)_i − T_i δ_i‖² over the points G of a
                 ///< volumetric graph (closed meshes only), which resists volume loss under
                 ///< large edits
};

/// The graph term of `Method::Volumetric`.
enum class GraphEnergy
{
    Laplacian,  ///< α Σ_{i∈G} ‖(L_G x)_i − T_i δ_i‖², the paper's: the graph Laplacian L_G's
                ///< coordinates δ = L_G·P kept up to each point's transform; its normal matrix
                ///< α L_Gᵀ L_G couples two rings of neighbours. The default
    Edges,      ///< α Σ_{(i,j)∈E_G} w_ij ‖x_i − x_j − T_ij (p_i − p_j)‖², T_ij = ½(T_i + T_j):
                ///< the graph's edge vectors kept up to their transforms (a Poisson energy over
                ///< the volume, Yu et al. 2004); its normal matrix is the graph's weighted
                ///< Laplacian (one ring), whose factor is far sparser (see docs/vgl.md)
};

/// How the handle and fixed sets hold.
enum class ConstraintMode
{
    Soft,  ///< weighted least-squares terms w‖x_i − q_i‖² (the report's, with w = 1): the
           ///< handle reaches its targets only approximately; the default
    Hard,  ///< the handle exactly at its targets and the fixed set exactly at rest, eliminated
           ///< from the system (a smaller factorisation; the weights are unused)
};

/// Options of a deformation. The defaults are the paper's choices; `report()` gives the
/// reproduction report's system exactly.
struct DeformationOptions
{
    LaplacianOptions laplacian;  ///< default: cotangent, row-normalised, unclamped, degenerate
                                 ///< triangles skipped
    StrengthOptions strength;    ///< default: geodesic distance, smoothstep falloff
    Method method = Method::Surface;  ///< default: the surface Laplacian alone
    VolumetricGraphOptions graph;     ///< the graph of `Method::Volumetric` and its L_G weights
    GraphEnergy graph_energy = GraphEnergy::Laplacian;  ///< the graph term; default: the paper's
    double graph_weight = 3.0;  ///< α₀ ∈ [1e-8, 1e8]: the graph term's weight is
                                ///< α = α₀·|M|/|G| (surface vertices over graph points);
                                ///< default 3, the best of 1, 3, 10, 30 in docs/vgl.md (more
                                ///< keeps thin parts' volume but costs detail)
    Interpolation interpolation = Interpolation::Slerp;  ///< default: slerp
    SolverKind solver = SolverKind::Auto;  ///< default: the fastest Cholesky this build has
    Ordering ordering = Ordering::Auto;   ///< fill-reducing ordering of the CHOLMOD back ends;
                                          ///< default: AMD, METIS where it pays (volumetric
                                          ///< graphs of some size)
    ConstraintMode constraints = ConstraintMode::Soft;  ///< default: soft, as in the report
    double handle_weight = 1.0;  ///< w_H ∈ [1e-8, 1e8], soft-constraint weight of the handle;
                                 ///< default 1 (the report)
    double fixed_weight = 1.0;   ///< w_F ∈ [1e-8, 1e8], soft-constraint weight of the fixed set;
                                 ///< default 1
    int rotation_iterations = 0;  ///< local/global refinements of the transforms, ≥ 0: each
                                  ///< sets T_p = k_p R_p, R_p the rotation fitted to point p's
                                  ///< one-ring in the current solution, k_p the isotropic scale
                                  ///< the handle asks there, and back-substitutes once (see
                                  ///< `Deformer::deform`); default 0, the paper's explicit T_i
    double rotation_tolerance = 0.0;  ///< ≥ 0: the refinement stops before `rotation_iterations`
                                      ///< once an iteration moves no point of the system farther
                                      ///< than this fraction of the rest bounding-box diagonal;
                                      ///< default 0: every iteration runs
    bool preserve_volume = false;  ///< hold the signed volume of every part (a connected part
                                   ///< of the mesh, or several the system couples) at its rest
                                   ///< value: each solve then gives the energy's minimiser
                                   ///< under that constraint (see `Deformer::deform`); closed
                                   ///< meshes only; default off, as in the paper (whose graph
                                   ///< term only resists the loss)

    /// The report's system: uniform row-normalised weights, hop distance, linear falloff,
    /// matrix blend, LU, soft constraints of weight 1.
    static DeformationOptions report();
};

/// The domain [kMinWeight, kMaxWeight] of the three weights (`handle_weight`, `fixed_weight`,
/// `graph_weight`): outside it a weighted term swamps or vanishes under the Laplacian term in
/// double precision (and 1e308 overflows the matrix).
inline constexpr double kMinWeight = 1e-8;
inline constexpr double kMaxWeight = 1e8;

/// Checks every field of `options` against its documented domain: the three weights in
/// [kMinWeight, kMaxWeight] = [1e-8, 1e8], `rotation_iterations` ≥ 0, `rotation_tolerance` finite and ≥ 0,
/// `laplacian.degenerate_tolerance` in [0, 1], `strength.far_region` in (0, 1], a sigmoid
/// falloff's slope positive and its offset finite, `solver` one this build has. (The volumetric graph's options are
/// `volumetric_graph`'s to check.)
/// \throw InvalidOption naming the first field out of its domain ("handle_weight",
///        "laplacian.degenerate_tolerance", …) and why.
void validate(const DeformationOptions& options);

/// `validate(options)`, and what the options ask of `mesh`: `preserve_volume` a closed mesh.
/// \throw InvalidOption as above, or with field "preserve_volume" when the mesh has a boundary.
void validate(const DeformationOptions& options, const Mesh& mesh);

/// What one pose ran beyond its solve: the local/global refinement's iterations and the volume
/// constraint's back-substitutions (see `Deformer::deform`).
struct PoseStatistics
{
    int iterations = 0;      ///< iterations run: `rotation_iterations`, or fewer once converged
    double last_step = 0.0;  ///< the last iteration's largest point displacement, as a fraction
                             ///< of the rest vertices' bounding-box diagonal (in mesh units if
                             ///< the vertices all coincide; 0 when none ran)
    int volume_solves = 0;   ///< back-substitutions of `preserve_volume`, over every solve of
                             ///< the pose (0 without it)
};

/// An interactive Laplacian deformation session.
///
///     Deformer deformer(mesh, options);            // assembles L and δ, analyses the pattern
///     deformer.set_constraints(head, {});          // strength field, factorisation
///     Positions x = deformer.deform(HandleTransform::rotation_about({1, 0, 0}, 15));  // per pose
///
/// Vertices with an all-zero Laplacian row (isolated vertices; vertices whose every triangle is
/// degenerate) keep their rest position.
///
/// A session is used by one thread at a time (a pose updates its statistics); distinct sessions
/// share nothing and run in parallel.
class Deformer
{
  public:
    /// Copies the mesh (its connectivity and rest positions serve every later strength field);
    /// builds the volumetric graph for `Method::Volumetric`.
    /// \param progress  if given, told of the graph's construction (`Phase::Graph`) and, from
    ///        then on, of the session's phases (see `set_progress`); it must outlive the session
    ///        or be replaced first
    /// \throw InvalidInput when the mesh has no vertex, a coordinate is not finite or outside
    ///        the scale `validate_mesh` accepts (`kMaxCoordinate`, `kMinDiagonal`), or as
    ///        `laplacian_matrix` and (for the volumetric method) `volumetric_graph` do.
    /// \throw InvalidOption when `validate(options, mesh)` refuses the options.
    explicit Deformer(const Mesh& mesh, const DeformationOptions& options = {},
                      ProgressSink* progress = nullptr);

    /// The volumetric method on a graph built beforehand (shared by several sessions, or
    /// edited by hand).
    /// \throw InvalidInput when `options.method` is not `Method::Volumetric` or the graph's
    ///        first #V points are not the mesh's vertices; otherwise as the constructor above.
    Deformer(const Mesh& mesh, VolumetricGraph graph, const DeformationOptions& options,
             ProgressSink* progress = nullptr);
    ~Deformer();
    Deformer(Deformer&&) noexcept;
    Deformer& operator=(Deformer&&) noexcept;

    /// Sets the handle and fixed sets, and optionally a region of interest: computes the
    /// handle's strength field and factors the system. The only call that factorises; the
    /// symbolic analysis is reused while the set of unknowns stays the same. Beside a new
    /// analysis, the check that every part is constrained and the strength field run on a
    /// second thread.
    /// \param region the vertices that may move (the handle always may); the others stay at
    ///        rest and are eliminated, so a local edit of a large mesh factors only its region.
    ///        Empty: every vertex may move.
    /// \throw InvalidInput when the handle is empty, an index is out of range or repeated, the
    ///        handle and fixed sets overlap, or a connected part of the mesh has no constrained
    ///        vertex (the system would be singular).
    /// \throw TooLargeError, before factoring, when the factor would not fit in the memory
    ///        available, with the option changes that shrink it.
    /// \throw SolverError when the factorisation fails; the session then has no constraints
    ///        until the next successful call.
    void set_constraints(const VertexIndices& handle, const VertexIndices& fixed = {},
                         const VertexIndices& region = {});

    /// The sink that `set_constraints` tells of its phases (`Phase::Analysis` when the set of
    /// unknowns is new, `Phase::Factorization`, `Phase::Basis` for the matrix blend) and
    /// `deform` of a pose's (`Phase::Refinement` with `rotation_iterations` > 0, one
    /// `Phase::Volume` per solve with `preserve_volume`); nullptr: none (the default).
    void set_progress(ProgressSink* progress);

    /// Sets `options().rotation_iterations` and `rotation_tolerance` without refactoring or
    /// solving: the refinement's weights are built when first needed (the matrix blend's basis
    /// already holds every graph point that the volumetric method's refinement starts from).
    /// \throw InvalidOption as `validate` does for these two options.
    void set_refinement(int iterations, double tolerance = 0.0);

    /// The deformed positions for a handle transform: T_i from the strength field and
    /// `options.interpolation`, q_i = transform.apply(p_i) on the handle, the fixed set at rest.
    /// With the matrix blend, T_i = s_i·A + (1 − s_i)·I and q = A·p + t are linear in (A, t),
    /// so x = U·Aᵀ + V + w·tᵀ for a basis (U, V, w) solved once per constraint set (four
    /// columns: U and w; V = P − U, since the identity pose returns the rest positions P): a pose
    /// costs a pass over #V × 3 numbers, not a back-substitution. Slerp back-substitutes.
    ///
    /// With `options.rotation_iterations` = m > 0 that solution is refined m times: every point
    /// p of the system (the vertices; for the volumetric method every graph point) gets the
    /// rotation R_p of `fit_rotations` that maps its rest one-ring onto the current one, with
    /// weights the positive off-diagonal weights of its rows of L (negative cotangents count as
    /// 0) and of the graph Laplacian L_G (inverse length or uniform, as `options.graph`), each
    /// operator's row scaled to sum 1; then T_p = k_p R_p, where k_p = 1 + s_p (σ − 1) carries
    /// the isotropic part σ = (det S)^⅓ of the handle's stretch S as slerp interpolates it (1
    /// for a rotation, whatever the interpolation), and the system is solved again, the
    /// handle and fixed targets unchanged. A point without a positive weight keeps its explicit
    /// transform. Each iteration costs #points 3 × 3 SVDs and one back-substitution. With
    /// `options.rotation_tolerance` > 0 the iterations stop once one moves no point farther
    /// than that fraction of the rest bounding-box diagonal.
    ///
    /// With `options.preserve_volume` every solve (the pose's and each refinement's) is replaced
    /// by the energy's minimiser under V_c(x) = V_c(P) for every part c, V_c the signed volume of
    /// its triangles: the stationary point of E(x) − Σ_c λ_c (V_c(x) − V_c(P)). A part is a
    /// connected part of the mesh, or several that the system couples (a hand-edited graph
    /// joining them), whose volumes are then held as one sum. The solution x* becomes
    /// x* + Σ_c μ_c u_c, u = M⁻¹ ∇(6V)(x) over the unknowns (M the factored matrix; the parts
    /// decouple in it, so one 3-column back-substitution serves them all; μ_c is λ_c up to
    /// constant factors). From x = x* it repeats: u at the current x, each μ_c the root of the
    /// cubic V_c(x* + μ u_c) = V_c(P) that Newton's method converges to from its last value (0 at
    /// first; where Newton does not converge, a root bisected in the first sign change found
    /// outwards from that value), x = x* + Σ_c μ_c u_c, until a step moves no point farther than
    /// 1e-10 of the rest bounding-box diagonal. Every iterate has the rest volumes; the repetitions make it
    /// stationary, each at the cost of one back-substitution (how many a pose takes: docs/vgl.md;
    /// the matrix blend's pose then back-substitutes too). Soft constraints yield to it a little
    /// (their targets are terms of E); held points do not move, and a part with every point held
    /// keeps whatever volume they give it.
    /// \param statistics  if given, receives the iterations run, the last one's step and the
    ///        volume constraint's back-substitutions
    /// \return #V × 3 positions
    /// \throw InvalidInput when no `set_constraints` call has succeeded.
    /// \throw SolverError when the volume constraint's iteration does not converge, or a part's
    ///        cubic has no real root (its free points cannot restore its volume) or non-finite
    ///        coefficients;
    ///        a pose with non-finite positions is returned as the solve gave it.
    Positions deform(const HandleTransform& transform, PoseStatistics* statistics = nullptr) const;

    /// The general solve: any per-vertex transforms and any targets.
    /// \param transforms     #V linear maps T_i applied to δ_i (a graph point takes its anchor's,
    ///                       a graph edge ½(T_i + T_j) of its ends' anchors)
    /// \param handle_targets |H| × 3 targets, in the order of `handle()`
    /// \param fixed_targets  |F| × 3 targets, in the order of `fixed()`
    /// With `options.rotation_iterations` > 0 the solution is refined as the pose's is, with
    /// k_p = |det T_a|^⅓ of the point's anchor a.
    /// With `options.preserve_volume` the volume is held as for the pose.
    /// \param statistics  as for the pose
    /// \return #V × 3 positions
    /// \throw InvalidInput on sizes that do not match, or before constraints are set.
    /// \throw SolverError as for the pose.
    Positions deform(const std::vector<Mat3>& transforms, const Positions& handle_targets,
                     const Positions& fixed_targets, PoseStatistics* statistics = nullptr) const;

    const DeformationOptions& options() const;      ///< as given to the constructor (the refinement
                                                    ///< as `set_refinement` last set it)
    const Mesh& mesh() const;                       ///< the mesh as given to the constructor
    const LaplacianMatrix& laplacian() const;       ///< L and what its assembly met
    const Positions& rest_positions() const;        ///< P, #V × 3
    const Positions& laplacian_coordinates() const; ///< δ = L·P, #V × 3
    const VertexIndices& handle() const;            ///< the current handle (empty before constraints)
    const VertexIndices& fixed() const;             ///< the current fixed set
    Eigen::Index unknowns() const;                  ///< the order of the factored system
    const VolumetricGraph* graph() const;           ///< the volumetric graph, or nullptr
    const LinearSolver& solver() const;             ///< the factorisation (its back end, size)
    const StrengthField& strength() const;          ///< the current handle's strength field

  private:
    Deformer(const Mesh& mesh, std::optional<VolumetricGraph> graph, const DeformationOptions& options,
             ProgressSink* progress);

    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One-off deformation: a `Deformer` built, constrained and posed once.
/// \throw as `Deformer` does.
Positions deform(const Mesh& mesh, const VertexIndices& handle, const VertexIndices& fixed,
                 const HandleTransform& transform, const DeformationOptions& options = {});

}  // namespace lapdeform
