#pragma once
/// \file progress.h
/// Progress of long work as it happens: a sink that the library's long calls tell when each
/// phase begins, how far it has got and what it found when it ends.
///
///     class Printer : public ProgressSink { ... };   // a program's own presentation
///     Printer printer;
///     Deformer deformer(mesh, options, &printer);    // Graph (volumetric method)
///     deformer.set_constraints(handle, fixed);       // Analysis, Factorization, Basis
///
/// Phases nest: a `Phase::Scheme` of `compare` holds the phases of its session's setup (its
/// `Graph`, `Analysis`, `Factorization`, `Basis`). `advance` and `end` always concern the
/// innermost phase begun and not yet ended. Without a sink (nullptr, every
/// call's default) nothing is reported and nothing is computed for it.

#include <cstdint>
#include <string_view>
#include <vector>

namespace lapdeform {

/// What a phase of work is; `size` in `ProgressSink::begin` counts what it works on.
enum class Phase
{
    Graph,          ///< `volumetric_graph`: size = the surface's vertices
    Analysis,       ///< symbolic analysis of a session's system: size = its matrix's stored
                    ///< non-zeros (both triangles), which its cost follows more than the order
    Factorization,  ///< numeric factorisation of a session's system: size = as the analysis's
    Basis,          ///< the matrix blend's pose basis, four solves: size = the unknowns
    Refinement,     ///< a pose's rotation refinement: size = the iterations asked for
    Volume,         ///< a pose's volume constraint (its back-substitutions): size = the unknowns
    Comparison,     ///< one pass of `compare` over its schemes: size = the schemes
    Scheme,         ///< one scheme (a row) of `compare`, in order: its setup (its timed poses
                    ///< report nothing, so that no bar is drawn in their time);
                    ///< size = the mesh's vertices
    Frames,         ///< `CurveDeformer::retarget`'s frames: size = the frames
};

/// "graph", "analysis", "factorization", "basis", "refinement", "volume", "comparison",
/// "scheme", "frames".
std::string_view to_string(Phase phase);

/// One figure of what a phase did: a count or a measure, named by a noun phrase ("unknowns",
/// "factor non-zeros", "inner-shell points"), in the phase's units (no timings: the sink keeps
/// the time).
struct Figure
{
    std::string_view name;  ///< a string literal
    double value = 0.0;
};

/// Receives the phases of long work. The calls come from the thread that made the library call
/// (a phase's work may use others meanwhile).
class ProgressSink
{
  public:
    virtual ~ProgressSink() = default;

    /// A phase begins (inside the innermost phase not yet ended, if any).
    virtual void begin(Phase phase, std::int64_t size) = 0;

    /// The innermost phase has done `fraction` ∈ [0, 1] of its work: non-decreasing within a
    /// phase, 1 just before its successful end. Phases that cannot tell report only the 1.
    virtual void advance(double fraction) = 0;

    /// The innermost phase ends: `completed` with what it found, or not (it threw; `figures`
    /// is then empty).
    virtual void end(bool completed, const std::vector<Figure>& figures) = 0;
};

/// A sink that keeps every call, in order: for tests, and for programs that replay them.
class ProgressRecord : public ProgressSink
{
  public:
    /// One call received.
    struct Event
    {
        enum Kind
        {
            Begin,
            Advance,
            End,
        };
        Kind kind = Begin;
        Phase phase = Phase::Graph;  ///< the phase begun, advanced or ended
        std::int64_t size = 0;       ///< Begin: as given
        double fraction = 0.0;       ///< Advance: as given
        bool completed = false;      ///< End: as given
        std::vector<Figure> figures; ///< End: as given
    };

    void begin(Phase phase, std::int64_t size) override;
    void advance(double fraction) override;
    void end(bool completed, const std::vector<Figure>& figures) override;

    const std::vector<Event>& events() const { return events_; }

  private:
    std::vector<Event> events_;
    std::vector<Phase> open_;  // the phases begun and not ended, innermost last
};

}  // namespace lapdeform
