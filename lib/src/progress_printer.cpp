#include <lapdeform/progress_printer.h>
#include <lapdeform/timing.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace lapdeform {

namespace {

double seconds_between(std::chrono::steady_clock::time_point from,
                       std::chrono::steady_clock::time_point to)
{
    return std::chrono::duration<double>(to - from).count();
}

// A line's first column: the phase's word, padded as a program's own lines are.
std::string label_of(Phase phase)
{
    switch (phase)
    {
    case Phase::Graph: return "graph    ";
    case Phase::Analysis: return "analysis ";
    case Phase::Factorization: return "factor   ";
    case Phase::Basis: return "basis    ";
    case Phase::Refinement: return "refine   ";
    case Phase::Volume: return "volume   ";
    case Phase::Comparison:
    case Phase::Scheme: return "compare  ";
    case Phase::Frames: return "frames   ";
    }
    return "phase    ";
}

std::string begin_text(Phase phase, std::int64_t size)
{
    const std::string n = std::to_string(size);
    switch (phase)
    {
    case Phase::Graph: return "building the volumetric graph of " + n + " vertices";
    case Phase::Analysis: return "ordering and analysing a system of " + n + " non-zeros";
    case Phase::Factorization: return "factorising a system of " + n + " non-zeros";
    case Phase::Basis: return "solving the pose basis over " + n + " unknowns";
    case Phase::Scheme: return "setting up and posing";
    default: return "";
    }
}

std::string figure_value(double value)
{
    char text[32];
    if (value == std::round(value) && std::abs(value) < 1e15)
        std::snprintf(text, sizeof text, "%lld", static_cast<long long>(value));
    else
        std::snprintf(text, sizeof text, "%.6g", value);
    return text;
}

}  // namespace

bool announced(Phase phase, std::int64_t size)
{
    switch (phase)
    {
    case Phase::Graph: return size >= kAnnouncedGraphVertices;
    case Phase::Scheme: return true;
    case Phase::Analysis: return size >= kAnnouncedAnalysisNonZeros;
    case Phase::Factorization: return size >= kAnnouncedNonZeros;
    case Phase::Basis: return size >= kAnnouncedUnknowns;
    default: return false;
    }
}

std::string progress_bar(std::string_view label, double fraction, double seconds, int width)
{
    const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
    const int cells = std::max(width, 0);
    const int filled = static_cast<int>(std::floor(f * cells));
    char tail[48];
    std::snprintf(tail, sizeof tail, "] %3d%%  %.0f s", static_cast<int>(std::floor(f * 100.0)),
                  std::max(seconds, 0.0));
    return std::string(label) + "[" + std::string(filled, '#') + std::string(cells - filled, ' ') +
           tail;
}

std::string end_line(std::string_view label, const std::vector<Figure>& figures, double ms)
{
    std::string text(label);
    for (std::size_t k = 0; k < figures.size(); ++k)
        text += (k == 0 ? "" : ", ") + figure_value(figures[k].value) + " " +
                std::string(figures[k].name);
    return text + (figures.empty() ? "done in " : " in ") + format_ms(ms);
}

ProgressPrinter::ProgressPrinter(std::ostream& out, const ProgressPrinterOptions& options)
    : out_(out), options_(options)
{
}

ProgressPrinter::~ProgressPrinter()
{
    clear_bar();
}

void ProgressPrinter::line(const std::string& text) const
{
    if (options_.quiet)
        return;
    const bool redraw = bar_shown_;
    clear_bar();
    out_ << text << '\n' << std::flush;
    if (redraw)
        draw_bar();
}

void ProgressPrinter::warning(const std::string& text) const
{
    const bool redraw = bar_shown_;
    clear_bar();
    out_ << "warning: " << text << '\n' << std::flush;
    if (redraw)
        draw_bar();
}

void ProgressPrinter::begin(Phase phase, std::int64_t size)
{
    clear_bar();
    Open open{phase, label_of(phase), Clock::now(), announced(phase, size)};
    if (phase == Phase::Comparison)
        scheme_ = 0;
    if (phase == Phase::Scheme)
    {
        const int k = scheme_++;
        open.label += (k < static_cast<int>(schemes_.size()) ? schemes_[static_cast<std::size_t>(k)]
                                                             : "scheme " + std::to_string(k + 1)) +
                      ": ";
    }
    if (open.announced && !options_.quiet)
        out_ << open.label << begin_text(phase, size) << '\n' << std::flush;
    open_.push_back(std::move(open));
}

void ProgressPrinter::advance(double fraction)
{
    if (open_.empty())
        return;
    open_.back().fraction = fraction;
    if (!options_.terminal || options_.quiet)
        return;
    const auto now = Clock::now();
    if (seconds_between(open_.back().start, now) < options_.bar_delay_seconds ||
        (bar_shown_ && seconds_between(drawn_, now) < options_.bar_interval_seconds))
        return;
    draw_bar();
}

void ProgressPrinter::end(bool completed, const std::vector<Figure>& figures)
{
    if (open_.empty())
        return;
    clear_bar();
    const Open open = std::move(open_.back());
    open_.pop_back();
    // A graph's figures are printed whatever its size: they are the session's graph.
    if (completed && (open.announced || open.phase == Phase::Graph))
        line(end_line(open.label, figures, 1000.0 * seconds_between(open.start, Clock::now())));
}

void ProgressPrinter::clear_bar() const
{
    if (!bar_shown_)
        return;
    out_ << '\r' << std::string(bar_length_, ' ') << '\r' << std::flush;
    bar_shown_ = false;
}

void ProgressPrinter::draw_bar() const
{
    if (open_.empty() || !options_.terminal || options_.quiet)
        return;
    const Open& open = open_.back();
    const auto now = Clock::now();
    const std::string bar = progress_bar(open.label, open.fraction,
                                         seconds_between(open.start, now), options_.bar_width);
    out_ << '\r' << bar << std::flush;
    bar_length_ = bar.size();
    bar_shown_ = true;
    drawn_ = now;
}

}  // namespace lapdeform
