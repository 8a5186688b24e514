#pragma once
/// \file curve.h
/// Curve-driven editing and deformation retargeting (Zhou et al., "Large Mesh Deformation Using
/// the Volumetric Graph Laplacian", SIGGRAPH 2005, its editing system; see docs/method.md): a
/// control curve of mesh vertices is given a target polyline, every curve vertex a local
/// transform from the change of the curve there, every mesh vertex the transform of its nearest
/// curve vertex faded towards the identity by a strength field, and the Laplacian energy of
/// `deformation.h` is solved with the curve vertices at their targets.
///
/// The choices made where the paper leaves one open:
/// - Screen plane: a view (azimuth, elevation) gives the same camera axes as `render --view`:
///   `front` looks along −z with x to the right and y up. Screen coordinates are (right·p,
///   up·p), their origin the world origin projected; depth is towards·p (larger is nearer).
/// - Visibility (stroke picking): a vertex is visible when the ray from it towards the camera
///   (orthographic: along +towards) meets no triangle but its own incident ones (an exact ray
///   test on a bounding-volume hierarchy; hits on edges count, so a vertex behind an edge is
///   hidden). A silhouette vertex is visible.
/// - Stroke picking (`StrokePick`) keeps, by default, one vertex a step along the stroke: the
///   stroke is resampled every quarter of the mesh's mean edge length and each sample takes its
///   nearest visible vertex within the radius (repeats dropped), so the curve follows the stroke
///   one vertex wide however wide the radius. `StrokePick::Band` takes every visible vertex
///   within the radius instead, ordered by the arc length of its nearest stroke point (ties by
///   depth, nearest first, then index): a band several vertices wide at the radius of an edge.
/// - Arc length: a 2D target is matched to the rest curve projected into the screen plane (what
///   the user sees), and each target point keeps the depth of its curve vertex; a 3D target to
///   the rest curve in space. Curve vertex i, at fraction u_i = s_i / L of the rest curve's
///   length, takes the target polyline's point at arc length u_i·L'.
/// - Tangents are central differences of the curve's neighbours (one-sided at the ends). The
///   local rotation takes the rest tangent to the target tangent: for a 2D target a rotation
///   about the view axis by the signed angle between the projected tangents; for a 3D target the
///   minimal rotation (about t × t'). A curve does not say how the surface twists about it, so
///   the 3D rotation assumes no twist. A vertex whose rest or target tangent vanishes keeps the
///   identity rotation.
/// - Scale: the ratio of the target's to the rest curve's length over the same two segments
///   (in the screen plane for a 2D target), isotropic; on, off, or clamped to a range.
/// - Propagation: each vertex takes the local transform of its nearest curve vertex by
///   shortest paths over edge lengths (several curves: the nearest curve's), and the strength
///   s_i of `strength_field` with the union of the curves as handle; T_i blends the identity with
///   that transform by s_i (`LinearBlend`: slerp or the matrix blend). Fixed vertices take the
///   identity. With `FalloffKind::None` every vertex takes its nearest curve vertex's transform.

#include <lapdeform/deformation.h>
#include <lapdeform/strength_field.h>
#include <lapdeform/transform.h>
#include <lapdeform/types.h>

#include <filesystem>
#include <functional>
#include <istream>
#include <optional>
#include <string_view>
#include <vector>

namespace lapdeform {

/// A polyline: k points, one a row, 2 columns (screen plane) or 3 (world).
using Polyline = Eigen::MatrixXd;

/// An orthographic camera's axes: the rows of `view_rotation` (camera.h).
struct ScreenPlane
{
    Vec3 right = Vec3::UnitX();    ///< screen x; default (front) +x
    Vec3 up = Vec3::UnitY();       ///< screen y; default +y
    Vec3 towards = Vec3::UnitZ();  ///< from the scene towards the camera, which looks along
                                   ///< −towards; default +z

    /// The camera from azimuth `azimuth` (degrees about +y, from +z towards +x) and elevation
    /// `elevation` (degrees above the x–z plane), +y up on the screen (−z when looking straight
    /// down, +z straight up): `view_rotation` of that `View`.
    /// \throw InvalidInput when a value is not finite or the elevation is outside [−90, 90].
    static ScreenPlane from_view(double azimuth, double elevation);

    /// \return (right·p, up·p).
    Eigen::Vector2d project(const Vec3& p) const { return {right.dot(p), up.dot(p)}; }

    /// \return the point of screen coordinates `s` at depth `depth` (towards·p).
    Vec3 lift(const Eigen::Vector2d& s, double depth) const
    {
        return s.x() * right + s.y() * up + depth * towards;
    }

    /// \return `points` (n × 2 screen coordinates) lifted row by row to the depth of the same
    ///         row of `depths` (n × 3 positions), n × 3
    /// \pre the two have the same number of rows
    Positions lift(const Polyline& points, const Positions& depths) const;
};

/// Parses a view as `parse_view` does (camera.h): `front` (0,0: from +z), `side` (90,0: from +x), `top`
/// (0,90: from +y) or `AZ,EL` in degrees.
/// \throw InvalidInput naming `text` on anything else or an elevation outside [−90, 90].
ScreenPlane parse_screen_plane(std::string_view text);

/// Reads a polyline (a target, or a stroke): one point a line, 2 or 3 numbers separated by white
/// space; `#` starts a comment that runs to the end of the line; blank lines are skipped.
/// \param source name used in messages (the file name)
/// \return k × 2 or k × 3 points, k ≥ 2
/// \throw InvalidInput naming `source` and the line on a token that is not a finite number, a
///        point of other than 2 or 3 numbers or of a count other than the first point's; naming
///        `source` when it has fewer than 2 points.
Polyline read_polyline(std::istream& in, std::string_view source);

/// Reads 0-based vertex ids in the order given, separated by white space (`#` comments as for
/// `read_polyline`); unlike `read_vertex_ids` they are neither sorted nor checked against a mesh
/// (`curve_from_ids` does that).
/// \throw InvalidInput naming `source` and the line on a token that is not a non-negative integer.
VertexIndices read_curve_ids(std::istream& in, std::string_view source);

/// `read_polyline` of a file, named in messages.
/// \throw IoError naming `file` when it cannot be opened; InvalidInput as `read_polyline`.
Polyline read_polyline(const std::filesystem::path& file);

/// `read_curve_ids` of a file, named in messages.
/// \throw IoError naming `file` when it cannot be opened; InvalidInput as `read_curve_ids`.
VertexIndices read_curve_ids(const std::filesystem::path& file);

/// Whether consecutive curve vertices must share an edge.
enum class CurveAdjacency
{
    Path,     ///< consecutive vertices share a mesh edge (a path over the mesh); the default
    Sequence, ///< any ordered vertices (as a stroke picks them)
};

/// A control curve from ordered vertex ids.
/// \param ids at least 2 vertex indices, in the curve's order
/// \return `ids`
/// \throw InvalidInput naming the vertex when there are fewer than 2 ids, an id is out of range
///        or repeated, or (for `CurveAdjacency::Path`) naming the pair that shares no edge.
VertexIndices curve_from_ids(const Mesh& mesh, const VertexIndices& ids,
                             CurveAdjacency adjacency = CurveAdjacency::Path);

/// A control curve through `waypoints`, consecutive ones joined by a shortest path over the
/// mesh's edges (Dijkstra over edge lengths; of equally short paths, the one Dijkstra's
/// smallest-index tie rule settles first).
/// \param waypoints at least 2 vertex indices, consecutive ones distinct
/// \return the vertices of the joined paths, each waypoint once
/// \throw InvalidInput when there are fewer than 2 waypoints, one is out of range, two
///        consecutive ones are equal or not connected, or the paths meet (a vertex would repeat;
///        the message names it).
VertexIndices curve_from_waypoints(const Mesh& mesh, const VertexIndices& waypoints);

/// \return #V flags: whether each vertex is visible in `view` (see the file comment); `x` the
///         positions (#V × 3) to test, the mesh's connectivity.
/// \pre x.rows() == mesh.n_vertices()
std::vector<char> visible_vertices(const Mesh& mesh, const Positions& x, const ScreenPlane& view);

/// Which of the visible vertices near a stroke make the curve.
enum class StrokePick
{
    Thin, ///< one vertex a step: each stroke sample (every quarter of the mean edge length) takes
          ///< its nearest visible vertex within the radius (ties: nearer the camera, then the
          ///< lower index), a vertex once, in the order of the samples; the default
    Band, ///< every visible vertex within the radius, ordered along the stroke
};

/// Options of `curve_from_stroke`.
struct StrokeOptions
{
    double radius = 0.0; ///< screen distance within which a vertex is picked, in mesh units,
                         ///< ≥ 0; 0 (the default): the mesh's mean edge length for
                         ///< `StrokePick::Thin` (every point of a triangle of such edges is that
                         ///< near a corner), half of it for `StrokePick::Band`
    StrokePick pick = StrokePick::Thin; ///< default: one vertex a step
};

/// A control curve from a stroke drawn in a view: visible vertices projecting within
/// `options.radius` of the stroke polyline, ordered along it (see `StrokePick` and the file
/// comment).
/// \param stroke k × 2 screen points, k ≥ 2, finite
/// \return the picked vertices in stroke order (a `CurveAdjacency::Sequence` curve)
/// \throw InvalidInput when the stroke has fewer than 2 points or 2 columns, a point is not
///        finite, the radius is negative or not finite, or fewer than 2 vertices are picked.
VertexIndices curve_from_stroke(const Mesh& mesh, const ScreenPlane& view, const Polyline& stroke,
                                const StrokeOptions& options = {});

/// \return the cumulative arc lengths of a polyline (k rows, any columns): s_0 = 0,
///         s_j = s_{j−1} + ‖p_j − p_{j−1}‖.
std::vector<double> arc_lengths(const Polyline& polyline);

/// The points of `polyline` at arc lengths `s` (clamped to [0, L]): on segment j with
/// s_j ≤ s ≤ s_{j+1}, p_j + (s − s_j)/(s_{j+1} − s_j)·(p_{j+1} − p_j) (the first such segment of
/// positive length; exactly p_j at s = s_j).
/// \return s.size() × polyline.cols() points
/// \throw InvalidInput when the polyline has fewer than 2 points, or a point or an s is not finite.
Polyline resample_by_arc_length(const Polyline& polyline, const std::vector<double>& s);

/// The target point of every vertex of a curve: the target polyline resampled at the rest
/// curve's arc-length fractions, scaled to the target's length (see the file comment).
/// \param rest   n × 3 positions of the curve's vertices, n ≥ 2, in order
/// \param target k × 2 (screen plane of `view`; the depths are the rest points') or k × 3
/// \return n × 3 target points
/// \throw InvalidInput when the target has fewer than 2 points, neither 2 nor 3 columns, a point
///        that is not finite, or zero length; when the rest curve has fewer than 2 points or zero
///        length (in the screen plane, for a 2D target: a curve seen end-on).
Positions curve_targets(const Positions& rest, const Polyline& target,
                        const ScreenPlane& view = {});

/// How the local transforms scale.
enum class CurveScaling
{
    On,      ///< σ_i, the ratio of target to rest length about vertex i; the default
    Off,     ///< σ_i = 1: rotations only
    Clamped, ///< σ_i clamped to [min_scale, max_scale]
};

/// Options of `curve_transforms`.
struct CurveTransformOptions
{
    CurveScaling scaling = CurveScaling::On; ///< default: on
    double min_scale = 0.5; ///< lower clamp of `CurveScaling::Clamped`, > 0; default 0.5
    double max_scale = 2.0; ///< upper clamp, ≥ min_scale; default 2
};

/// The local transform of every curve vertex: the rotation taking its rest tangent to its target
/// tangent, times the isotropic scale σ_i (see the file comment), as a `HandleTransform` with
/// pivot and translation zero (only the linear part is used).
/// \param rest    n × 3 curve positions
/// \param targets n × 3 target points (as `curve_targets` gives them)
/// \param screen  the view of a 2D target (rotations about its axis; lengths in its plane), or
///                none for a 3D target (minimal rotations; lengths in space)
/// \return n transforms
/// \throw InvalidInput when the sizes differ, n < 2, or the scale options are out of range.
std::vector<HandleTransform> curve_transforms(const Positions& rest, const Positions& targets,
                                              const std::optional<ScreenPlane>& screen,
                                              const CurveTransformOptions& options = {});

/// Which curve vertex each mesh vertex follows, and how strongly.
struct CurveField
{
    std::vector<int> curve;     ///< #V: the nearest curve (an index into the curves); −1 where
                                ///< no curve is reachable
    std::vector<int> position;  ///< #V: that curve vertex's position along its curve; −1 where
                                ///< no curve is reachable
    StrengthField strength;     ///< `strength_field` of the curves' union, fixed set as given
    std::vector<char> fixed;    ///< #V flags of the fixed set
};

/// The field of `curves`: the nearest curve vertex by shortest paths over edge lengths (of equally
/// near ones, the one the search reaches first), the strength as `strength_field` gives it with
/// the curves' union as handle.
/// \throw InvalidInput when there is no curve, a curve is empty, a vertex is out of range or on
///        two curves (or twice on one), a fixed vertex is on a curve, or as `strength_field`.
CurveField curve_field(const Mesh& mesh, const std::vector<VertexIndices>& curves,
                       const VertexIndices& fixed = {}, const StrengthOptions& strength = {});

/// The per-vertex transforms T_i = LinearBlend(local[c_i][k_i], interpolation)(s_i), c_i and k_i
/// the nearest curve and position of `field`, s_i its strength; the identity on the fixed set and
/// unreachable vertices.
/// \param local one list per curve, as long as the curve
/// \return #V matrices
/// \throw InvalidInput when a vertex's nearest curve or position has no local transform.
std::vector<Mat3> propagate_curve_transforms(const CurveField& field,
                                             const std::vector<std::vector<HandleTransform>>& local,
                                             Interpolation interpolation);

/// How a frame's targets meet their curve's vertices.
enum class CurveMatch
{
    ArcLength, ///< a polyline of any number of points, resampled by arc length (`pose`); default
    Vertices,  ///< one point per curve vertex, in the curve's order, as it is (`pose_points`)
};

/// Options of a curve edit.
struct CurveOptions
{
    DeformationOptions deformation;   ///< the solve: method, weights, strength field (distance and
                                      ///< falloff from the curves), interpolation, constraints
                                      ///< (the curves take the handle's role and weight),
                                      ///< refinement, volume; default as `DeformationOptions`
    CurveTransformOptions transforms; ///< the local transforms' scaling; default on
    ScreenPlane view;                 ///< the screen plane of 2D targets; default front
};

/// What a curve session has done.
struct CurveStatistics
{
    int factorizations = 0; ///< successful `set_curves` calls (each factors the system once)
    int poses = 0;          ///< successful `pose` calls
};

/// One posed frame.
struct CurvePose
{
    Positions positions;       ///< #V × 3 deformed positions
    Positions targets;         ///< the curve vertices' targets, curves concatenated (n × 3)
    double max_error = 0.0;    ///< max over the curve vertices of ‖x_i − q_i‖, mesh units
    double rms_error = 0.0;    ///< root mean square of the same distances
    PoseStatistics statistics; ///< the solve's refinement and volume statistics
};

/// An interactive curve-editing session on a `Deformer`: the curve vertices are its handle (in
/// the curves' order), the fixed set stays at rest; `set_curves` factors once, `pose` solves for
/// one set of targets, so retargeting (a target polyline per frame) costs one factorisation and
/// one solve per frame.
///
///     CurveDeformer session(mesh, options);
///     session.set_curves({tail}, body);          // strength field, factorisation
///     for (const Polyline& frame : frames)       // 2D polylines in options.view's plane
///         Positions x = session.pose({frame}).positions;
///
/// One thread at a time, as for `Deformer`.
class CurveDeformer
{
  public:
    /// \param progress  if given, told of the session's phases (as `Deformer`'s) and of
    ///        `retarget`'s frames; it must outlive the session
    /// \throw InvalidInput as `Deformer`'s constructor and `CurveTransformOptions` checks do.
    explicit CurveDeformer(const Mesh& mesh, const CurveOptions& options = {},
                           ProgressSink* progress = nullptr);

    /// Sets the curves (each at least 2 vertices) and the fixed set: the field of
    /// `curve_field` and the factorisation of `Deformer::set_constraints`. Fixed vertices that
    /// are on a curve follow the curve (`deformer().fixed()` is the fixed set without them).
    /// \throw InvalidInput as `curve_field` and `Deformer::set_constraints` do, or when a curve
    ///        has fewer than 2 vertices; SolverError when the factorisation fails.
    void set_curves(const std::vector<VertexIndices>& curves, const VertexIndices& fixed = {});

    /// Solves for one target polyline per curve (each k × 2 in `options.view`'s plane or k × 3;
    /// see `curve_targets`).
    /// \throw InvalidInput before `set_curves`, when the number of targets is not the number of
    ///        curves (the message names the curve), or as `curve_targets` does; SolverError as
    ///        `Deformer::deform` does.
    CurvePose pose(const std::vector<Polyline>& targets) const;

    /// Solves with every curve vertex's own target, not resampled: one point per curve vertex,
    /// in the curve's order (each n × 2 in `options.view`'s plane, lifted to its vertex's rest
    /// depth as `curve_targets` lifts, or n × 3). The local transforms come from these points as
    /// `pose` takes them from its resampled ones, so the rest curve's own points (projected, or
    /// in space) give the rest shape.
    /// \throw InvalidInput before `set_curves`, when the number of point sets is not the number of
    ///        curves, when a set has other than its curve's number of rows or 2 or 3 columns, or
    ///        a point is not finite (the messages name the curve and the point); SolverError as
    ///        `Deformer::deform` does.
    CurvePose pose_points(const std::vector<Polyline>& points) const;

    /// Makes `view` the screen plane of later 2D targets (`options().view`); the factorisation
    /// stays.
    void set_view(const ScreenPlane& view) { options_.view = view; }

    /// Sets the rotation refinement of later poses (`Deformer::set_refinement`): the
    /// factorisation stays.
    /// \throw InvalidOption as `Deformer::set_refinement`
    void set_refinement(int iterations, double tolerance);

    /// Retargeting: `pose(frames[k])` (or `pose_points(frames[k])` when `match` is
    /// `CurveMatch::Vertices`) for each frame in order, each handed to `each(k, pose)` as soon as
    /// it is solved (so that a long animation is written as it goes, not kept), as one
    /// `Phase::Frames` whose fraction is the frames done.
    /// \throw as `pose` (or `pose_points`) does for the first frame that fails (the frames
    ///        before it were handed on), and what `each` throws.
    void retarget(const std::vector<std::vector<Polyline>>& frames,
                  const std::function<void(std::size_t, const CurvePose&)>& each,
                  CurveMatch match = CurveMatch::ArcLength) const;

    const std::vector<VertexIndices>& curves() const { return curves_; }
    const CurveField& field() const { return field_; }
    const CurveStatistics& statistics() const { return statistics_; }
    const Deformer& deformer() const { return deformer_; }
    const CurveOptions& options() const { return options_; }

  private:
    // Poses the curves at targets q (one n × 3 set per curve), 2D ones (`screen`) rotating
    // about the view axis.
    CurvePose solve(const std::vector<Positions>& q, const std::vector<char>& screen) const;
    void check_targets(std::size_t count, const char* function) const;

    CurveOptions options_;
    ProgressSink* progress_;
    Deformer deformer_;
    std::vector<VertexIndices> curves_;
    std::vector<Positions> rest_;  // per curve: its vertices' rest positions, in order
    Positions fixed_targets_;      // the fixed set's rest positions: where it stays
    CurveField field_;
    mutable CurveStatistics statistics_; // counts poses, which do not change the session
};

/// One-off curve edit: a `CurveDeformer` set up and posed once.
/// \throw as `CurveDeformer` does.
CurvePose curve_deform(const Mesh& mesh, const std::vector<VertexIndices>& curves,
                       const std::vector<Polyline>& targets, const VertexIndices& fixed = {},
                       const CurveOptions& options = {});

}  // namespace lapdeform
