#pragma once
// The viewer's model: the session the user edits and what each of its actions does, apart
// from any window, so that the script language, the controls and the tests share one meaning.

#include <lapdeform/curve.h>
#include <lapdeform/deformation.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/render.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lapdeform::view {

/// The refinements a session takes at most: beyond, a typing slip.
constexpr int kMaxRefinements = 1000;

/// Where `Model::save(output)` writes a curve's targets: beside `output`, its stem followed by
/// "_target.txt" ("out/pose.obj" gives "out/pose_target.txt").
std::string curve_target_path(const std::string& output);

/// Where `Model::save(output)` writes a curve's vertex ids, one a line in the curve's order:
/// its stem followed by "_curve.txt".
std::string curve_ids_path(const std::string& output);

/// Everything the user can change, in the words of the `deform` command line.
struct Session
{
    std::string input;                ///< the mesh file
    std::vector<std::string> handle;  ///< selection words (see selection.h): their union
    std::vector<std::string> fixed;   ///< the same for the fixed set
    Vec3 axis = Vec3::UnitX();        ///< the rotation's axis (not normalised; zero: x)
    double degrees = 0.0;             ///< the rotation's angle
    Vec3 translation = Vec3::Zero();  ///< after the rotation
    std::string pivot = "origin";     ///< origin, centroid (of the handle's rest points) or X,Y,Z
    DeformationOptions options;
    StrokeOptions stroke;             ///< how a stroke picks a control curve (default thin)
    double reach = 0.2;               ///< a dragged curve target's reach, as a share of the
                                      ///< curve's length in [0, 1]; default 0.2, 0: it alone
    bool show_field = true;           ///< colour the mesh by the strength field
    View view{30.0, 20.0};            ///< the camera

    /// The `lapdeform deform` command line of the current edit, writing `output`: run, it writes
    /// the mesh the session shows.
    std::string command_line(const std::string& output) const;
};

/// The loaded mesh, its factorised session and the current pose. An action either succeeds, or
/// leaves the model as it was with `ok()` false and `status()` saying why.
class Model
{
  public:
    /// Loads `session` on `file`: see `ok()` for whether its selections and options held.
    Model(MeshFile file, Session session);

    /// Loads `session` on `file` with its selection words already resolved to `handle` and
    /// `fixed` (as `load_edit` resolves them), so that they are not resolved twice. Every
    /// session it builds tells `progress` of its phases (nullptr: none).
    Model(MeshFile file, Session session, VertexIndices handle, VertexIndices fixed,
          ProgressSink* progress = nullptr);

    const Session& session() const { return session_; }
    const MeshFile& file() const { return file_; }
    const Positions& current() const { return current_; }  ///< #V × 3, the pose shown
    const VertexIndices& handle() const { return handle_; }
    double setup_ms() const { return setup_ms_; }  ///< the last factorisation's time
    int sessions_built() const { return sessions_built_; }  ///< `Deformer`s constructed so far
    double solve_ms() const { return solve_ms_; }  ///< the last pose's time
    const PoseStatistics& statistics() const { return statistics_; }
    /// Counts the changes of what `panel()` and the view show (a window redraws when it moves).
    unsigned long revision() const { return revision_; }
    bool ok() const { return ok_; }  ///< whether the last action succeeded
    /// The last factorisation's time while the last action succeeded, else why it failed.
    const std::string& status() const { return ok_ ? factorised_ : error_; }

    /// Pose actions: a back-substitution on the existing factorisation.
    void set_rotation(const Vec3& axis, double degrees);
    void turn(double degrees);  ///< adds to the rotation's angle
    void set_translation(const Vec3& translation);
    /// \throw InvalidInput naming `pivot` unless it is origin, centroid or X,Y,Z.
    void set_pivot(const std::string& pivot);

    /// Actions that factorise again: the handle and the fixed set (selection words; empty: none)
    /// refactor the session, reusing its Laplacian, graph and symbolic analysis; the options
    /// build a new session. On a bad selection or option the previous session stays. A new
    /// handle leaves curve mode; a new fixed set or new options keep the curve and refactor it.
    void set_handle(const std::vector<std::string>& handle);
    void set_fixed(const std::vector<std::string>& fixed);
    void set_options(const DeformationOptions& options);

    /// The local/global refinement on the existing factorisation, then a pose (in curve mode a
    /// new curve session: `CurveDeformer` takes its refinement with its options).
    /// \throw InvalidInput when `iterations` is outside [0, kMaxRefinements] or `tolerance` is
    ///        negative or not finite.
    void set_refinement(int iterations, double tolerance);

    /// Curve mode (docs/method.md#curve-editing). A stroke, k × 2 points in the screen plane of
    /// the current view (right·p, up·p of `ScreenPlane::from_view`, mesh units, as `lapdeform
    /// curve --curve stroke:FILE` reads them), picks a control curve on the rest shape with
    /// `Session::stroke`; the curve's vertices take the handle's place (the fixed set stays) and
    /// are factorised once, on a curve session kept while the options stay. Each vertex's target
    /// starts at its own rest point, projected: the rest shape. The view the stroke was drawn in
    /// is the plane of the targets until the next stroke.
    void pick_curve(const Polyline& stroke);
    /// How later strokes pick (the current curve stays).
    void set_stroke(const StrokeOptions& stroke);
    /// Moves curve vertex `i`'s target to `target` (screen plane of the curve's view), and the
    /// targets within `Session::reach` of it along the curve (arc length of the rest curve in
    /// that plane) by the same displacement times 1 − smoothstep(distance / reach), so that a
    /// drag bends the curve rather than kinking it: one pose.
    /// \throw InvalidInput when no curve is picked, `i` is not a curve position or the target is
    ///        not finite.
    void set_curve_target(int i, const Eigen::Vector2d& target);
    /// \throw InvalidInput unless `reach` is in [0, 1].
    void set_reach(double reach);
    /// Every curve vertex's target from a drawn polyline (k × 2 in the curve's plane), matched to
    /// the curve by arc length as `curve_targets` matches: the pose `CurveDeformer::pose` gives.
    /// \throw InvalidInput when no curve is picked.
    void set_curve_shape(const Polyline& shape);
    /// Leaves curve mode: the handle session and its pose again.
    void clear_curve();
    const VertexIndices& curve() const { return curve_; }  ///< empty outside curve mode
    const Polyline& curve_targets() const { return targets_; }  ///< n × 2, the curve's plane
    const View& curve_view() const { return curve_view_; }  ///< the view the stroke was drawn in
    double curve_max_error() const { return curve_error_[0]; }  ///< max ‖x_i − q_i‖ on the curve
    double curve_rms_error() const { return curve_error_[1]; }  ///< its root mean square
    int curve_factorizations() const;  ///< of the curve session; 0 when none

    /// What is drawn, not solved.
    void set_show_field(bool show);
    void set_view(const View& view);
    /// Turns the camera; the elevation stays within [−89°, 89°].
    void orbit(double azimuth_degrees, double elevation_degrees);

    /// The current pose as a panel: coloured by the strength field when shown, the handle
    /// highlighted.
    Panel panel() const;

    /// The driver command that writes what the model shows to `output`: the session's
    /// `lapdeform deform` line, or in curve mode a `lapdeform curve` line that reads the curve
    /// (`--curve sequence:`) and its targets (`--match vertices --target`) from the files `save`
    /// writes beside `output` (`curve_ids_path`, `curve_target_path`), with the fixed set and the
    /// curve's view.
    std::string command_line(const std::string& output) const;

    /// Writes the current pose to `path` (any mesh format), and in curve mode the curve's ids to
    /// `curve_ids_path(path)` and its targets (one "x y" line per curve vertex, in the curve's
    /// plane) to `curve_target_path(path)`.
    /// \throw InvalidInput or IoError naming the file, as `Outputs` does (never the input).
    void save(const std::string& path) const;

  private:
    struct Sets  // a session's selections as vertex sets
    {
        VertexIndices handle, fixed;
    };

    Sets select(const Session& candidate) const;
    // A new session of `candidate` on `sets`.
    void build(const Session& candidate, Sets sets);
    // Runs `action`; then poses, or, where it throws an Error, records why and keeps the state.
    void attempt(const std::function<void()>& action);
    void rebuild(const Session& candidate);
    void set_curve(VertexIndices curve, const Session& candidate, const View& view, bool fresh);
    void pose_curve();
    void constrain(const Session& candidate);
    void pose();
    void pose_handle();  // `pose` after a change of the handle's transform
    HandleTransform transform() const;

    MeshFile file_;
    Session session_;
    Triangles faces_;
    Positions rest_, current_;
    VertexIndices handle_;
    ProgressSink* progress_ = nullptr;
    std::unique_ptr<Deformer> deformer_;
    std::unique_ptr<CurveDeformer> curve_session_;
    VertexIndices curve_;
    Polyline targets_;
    std::vector<double> along_;  // the rest curve's arc lengths in the curve's plane
    View curve_view_;
    double curve_error_[2] = {0.0, 0.0};
    // What curve mode changed that `deformer_` does not have yet: nothing, the fixed set (it
    // needs new constraints) or the options (it needs rebuilding).
    enum class Stale
    {
        None,
        Constraints,
        Options,
    };
    Stale handle_stale_ = Stale::None;
    double setup_ms_ = 0.0, solve_ms_ = 0.0;
    PoseStatistics statistics_;
    unsigned long revision_ = 0;
    int sessions_built_ = 0;
    bool ok_ = true;
    std::string factorised_, error_;
};

}  // namespace lapdeform::view
