#pragma once
/// \file progress_printer.h
/// A `ProgressSink` that prints the library's phases as lines on a stream, among a program's
/// own lines: a line when a phase that may take more than a second begins, its figures when
/// it ends, and on a terminal a bar redrawn in place while it runs.
///
///     ProgressPrinterOptions printing;
///     printing.terminal = isatty(STDERR_FILENO) == 1;  // a bar on a terminal only
///     ProgressPrinter printer(std::cerr, printing);
///     Deformer deformer(mesh, options, &printer);  // "factor   factorising a system of …"
///     printer.line("setup    done");
///
/// Every line starts with a nine-column label ("graph    ", "factor   ", a program's own
/// "load     "), so that the phases' lines and the program's line up.

#include <lapdeform/progress.h>

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lapdeform {

/// A phase of this size gets its begin and end lines: one that may take more than a second on
/// a small machine (a graph from `kAnnouncedGraphVertices` vertices; an analysis from
/// `kAnnouncedAnalysisNonZeros` stored non-zeros, a factorisation, whose fill makes it the far
/// longer, from `kAnnouncedNonZeros`; a pose basis from `kAnnouncedUnknowns` unknowns; each
/// scheme of a comparison, whatever its size: a row of the table). The others are quiet, but
/// for a graph's end line, which `ProgressPrinter` prints whatever the graph's size.
inline constexpr std::int64_t kAnnouncedGraphVertices = 10000;
inline constexpr std::int64_t kAnnouncedAnalysisNonZeros = 3000000;
inline constexpr std::int64_t kAnnouncedNonZeros = 300000;
inline constexpr std::int64_t kAnnouncedUnknowns = 100000;

/// \return whether a phase `phase` of size `size` (as `ProgressSink::begin` gives it) gets its
///         begin and end lines (see `kAnnouncedGraphVertices`).
bool announced(Phase phase, std::int64_t size);

/// The bar of a running phase, one terminal line: `label`, `width` cells filled in proportion
/// to `fraction` (clamped into [0, 1]; not a number counts as 0), the percentage rounded down
/// and the seconds so far: "graph    [##########          ]  50%  3 s".
std::string progress_bar(std::string_view label, double fraction, double seconds, int width);

/// A phase's end line: its `label`, then its figures as "VALUE NAME" joined by ", " (integers
/// in full, others with six significant digits), then " in TIME" (`format_ms(ms)`, timing.h),
/// or "done in TIME" without figures: "graph    14 surface points, 3 edges in 2.10 ms".
std::string end_line(std::string_view label, const std::vector<Figure>& figures, double ms);

/// How a `ProgressPrinter` prints.
struct ProgressPrinterOptions
{
    bool quiet = false;    ///< print only warnings; default false
    bool terminal = false; ///< the stream is a terminal: draw the bar (with carriage returns);
                           ///< default false: lines only
    double bar_delay_seconds = 1.0;    ///< a bar appears once its phase has run this long, so
                                       ///< that short phases do not flicker; default 1 s
    double bar_interval_seconds = 0.1; ///< the bar is redrawn at most this often; default 0.1 s
    int bar_width = 30;                ///< cells of the bar; default 30
};

/// Prints the phases it is told of, and a program's own lines among them, on one stream.
/// A phase's lines: "LABEL" then the begin text when `announced` ("graph    building the
/// volumetric graph of 20000 vertices", "compare  NAME: setting up and posing"), and
/// `end_line` when it completes (announced, or a graph). Not thread-safe: use it from the
/// thread that makes the library calls, as `ProgressSink` is called.
class ProgressPrinter : public ProgressSink
{
  public:
    /// Prints on `out`, which must outlive the printer.
    explicit ProgressPrinter(std::ostream& out, const ProgressPrinterOptions& options = {});
    /// Clears a bar still drawn (so that, say, an error's line follows on a clean line).
    ~ProgressPrinter() override;
    ProgressPrinter(const ProgressPrinter&) = delete;
    ProgressPrinter& operator=(const ProgressPrinter&) = delete;

    /// Prints `text` and a newline, unless quiet (clearing a bar first, drawing it again after).
    void line(const std::string& text) const;
    /// Prints "warning: TEXT" and a newline, also when quiet (clearing a bar first).
    void warning(const std::string& text) const;

    /// The names of a comparison's schemes, in order: each `Phase::Scheme` of a
    /// `Phase::Comparison` is labelled "compare  NAME: " (the k-th scheme without a name,
    /// "compare  scheme k: ").
    void name_schemes(std::vector<std::string> names) { schemes_ = std::move(names); }

    void begin(Phase phase, std::int64_t size) override;
    void advance(double fraction) override;
    void end(bool completed, const std::vector<Figure>& figures) override;

  private:
    using Clock = std::chrono::steady_clock;
    struct Open
    {
        Phase phase;
        std::string label; // "graph    ", "analysis ", "compare  cotan_slerp_surface: "
        Clock::time_point start;
        bool announced;
        double fraction = 0.0;
    };
    void clear_bar() const;
    void draw_bar() const;

    std::ostream& out_;
    ProgressPrinterOptions options_;
    std::vector<std::string> schemes_;
    int scheme_ = 0; // the next scheme's index in its pass
    std::vector<Open> open_;
    // The bar's state belongs to the terminal line, which `line` (const) redraws too.
    mutable bool bar_shown_ = false;
    mutable Clock::time_point drawn_;
    mutable std::size_t bar_length_ = 0;
};

}  // namespace lapdeform
