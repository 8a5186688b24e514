#pragma once
/// \file benchmark.h
/// The measurement protocol behind `lapdeform bench` and docs/performance.md: the setup and
/// per-pose times and the resident memory of one edit in one configuration, measured alike on
/// every mesh.
///
/// Each of R repetitions opens a new session — the `Deformer`'s construction and its
/// `set_constraints`, timed together as the setup — and then poses it P times, pose k being
/// `partial_transform(transform, k / P)` for k = 1 … P: the edit swept from its first step to
/// the full transform, as an interactive drag does. Each pose (one `Deformer::deform`) is timed
/// alone. A session is gone before the next is opened, so the peak resident memory is that of
/// one session over the memory held when the call began. Run one configuration per process:
/// the peak is the process's.

#include <lapdeform/compare.h>
#include <lapdeform/deformation.h>
#include <lapdeform/progress.h>
#include <lapdeform/transform.h>
#include <lapdeform/types.h>

#include <functional>
#include <vector>

namespace lapdeform {

/// One repetition's figures, as `BenchmarkOptions::on_repetition` receives them.
struct BenchmarkRepetition
{
    int index = 0;              ///< 0-based, below `BenchmarkOptions::repetitions`
    double setup_ms = 0.0;      ///< its session's construction and `set_constraints`, in ms
    double last_pose_ms = 0.0;  ///< its last pose (the full transform), in ms
};

/// Options of the protocol, apart from the session's own `DeformationOptions`.
struct BenchmarkOptions
{
    int poses = 5;        ///< P ∈ [1, 10000]: poses per session; default 5
    int repetitions = 3;  ///< R ∈ [1, 1000]: sessions, each set up anew; default 3
    /// If set, called after each repetition's last pose, on the calling thread, outside every
    /// timed interval; default none.
    std::function<void(const BenchmarkRepetition&)> on_repetition;
};

/// The median, minimum and maximum of a list of times, in ms.
struct TimeSpread
{
    double median_ms = 0.0;  ///< as `median` (timing.h) takes it
    double min_ms = 0.0;
    double max_ms = 0.0;
};

/// What `benchmark` measured. Times are wall-clock milliseconds (`Clock`, timing.h); memory is
/// resident memory in MiB (2^20 bytes), as `peak_resident_mib` and `resident_mib` read it.
struct BenchmarkResult
{
    std::vector<double> setup_ms;  ///< R setup times, one per repetition, in order
    std::vector<double> pose_ms;   ///< R × P pose times, repetition by repetition, each
                                   ///< repetition's in the order of its poses
    TimeSpread setup;              ///< of `setup_ms`
    TimeSpread pose;               ///< of `pose_ms`
    double loaded_rss_mib = 0.0;   ///< resident memory when the call began (the mesh loaded,
                                   ///< no session open)
    double peak_rss_mib = 0.0;     ///< the process's peak resident memory when the call ended,
                                   ///< ≥ `loaded_rss_mib`
    Positions last_pose;           ///< #V × 3: the last repetition's last pose, the full transform
};

/// Checks `options` against its documented domain.
/// \throw InvalidOption naming "poses" or "repetitions" ("BenchmarkOptions::poses: must be
///        between 1 and 10000") when a count is outside its range; `reason()` is the text after
///        the field's name, for a front end to name its own spelling of the option.
void validate(const BenchmarkOptions& options);

/// Opens one repetition's session, ready to pose: constructs the `Deformer` with `progress` as
/// its sink and sets its constraints. Its whole call is the repetition's setup time.
///
/// The protocol takes the session's opening as a callable, not only its options, for the
/// refusals: the library names its own fields ("DeformationOptions::handle_weight"), and a bad
/// option and a bad constraint set are both `InvalidInput`; only the code around each of the two
/// calls knows which of its user's arguments a refusal concerns. A front end so words them in
/// its own spelling: the driver opens each session with `options::open_session` and prefixes
/// `set_constraints`' refusals with "--handle/--fixed".
/// What it captures (the mesh, the constraints, the options) must outlive the `benchmark` call.
using SessionSetup = std::function<Deformer(ProgressSink* progress)>;

/// Runs the protocol (see the file's comment) on sessions that `setup` opens.
/// \param setup     opens each repetition's session (see `SessionSetup`)
/// \param transform the handle's full motion, the last pose of every repetition
/// \param options   the protocol's counts and its per-repetition callback
/// \param progress  if given, passed to `setup`, so that it is told of each setup's phases
///        (`Phase::Graph`, `Analysis`, `Factorization`, `Basis`); the poses run with no sink
///        (`Deformer::set_progress(nullptr)`), so their times hold no reporting. It must outlive
///        the call. Default nullptr
/// \throw InvalidOption as `validate(options)`, before any session is opened.
/// \throw SolverError when a pose is not finite, naming it ("pose 3 is not finite").
/// \throw whatever `setup`, `Deformer::deform` and `options.on_repetition` throw.
BenchmarkResult benchmark(const SessionSetup& setup, const HandleTransform& transform,
                          const BenchmarkOptions& options = {}, ProgressSink* progress = nullptr);

/// Runs the protocol on `mesh` with `deformation` options, each session opened as
/// `Deformer(mesh, deformation, progress)` and `set_constraints(edit.handle, edit.fixed,
/// edit.region)`, posed towards `edit.transform`.
/// \param mesh the rest mesh (#V vertices)
/// \param edit the handle, fixed set, region and transform, as `compare` takes them
/// \throw InvalidOption as `validate(options)`, then as `Deformer` throws.
/// \throw InvalidInput and SolverError as `Deformer`, `Deformer::set_constraints` and
///        `Deformer::deform` throw; SolverError when a pose is not finite.
BenchmarkResult benchmark(const Mesh& mesh, const ComparisonEdit& edit,
                          const DeformationOptions& deformation,
                          const BenchmarkOptions& options = {}, ProgressSink* progress = nullptr);

/// The process's peak resident memory so far, in MiB: getrusage's `ru_maxrss`, which Linux
/// gives in KiB (other systems differ: macOS gives bytes), or `resident_mib()` where that is
/// higher (the kernel's high-water mark can lag the resident set by some pages). Linux-specific.
double peak_resident_mib();

/// The process's resident memory now, in MiB, from /proc/self/statm (Linux-specific); where
/// that cannot be read, `peak_resident_mib()`. Never above a later `peak_resident_mib()`.
double resident_mib();

}  // namespace lapdeform
