#pragma once
// A phase reported to a ProgressSink for as long as the scope lasts: begun on construction,
// ended by `finish` or, when the work throws first, as not completed by the destructor. Every
// call is a no-op without a sink.

#include <lapdeform/progress.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace lapdeform::detail {

class ProgressScope
{
  public:
    ProgressScope(ProgressSink* sink, Phase phase, std::int64_t size) : sink_(sink)
    {
        if (sink_)
            sink_->begin(phase, size);
    }
    ~ProgressScope()
    {
        if (sink_)
            sink_->end(false, {});
    }
    ProgressScope(const ProgressScope&) = delete;
    ProgressScope& operator=(const ProgressScope&) = delete;

    // `fraction` clamped into [0, 1] and never below the last one, so that the sink's contract
    // holds whatever the caller's arithmetic.
    void advance(double fraction)
    {
        if (!sink_)
            return;
        last_ = std::max(last_, std::clamp(fraction, 0.0, 1.0));
        sink_->advance(last_);
    }

    // Done (fraction 1), with what the phase found; the scope then reports nothing more. The
    // figures become a vector only for a sink: a pose without one allocates nothing.
    void finish(std::initializer_list<Figure> figures = {})
    {
        if (!sink_)
            return;
        if (last_ < 1.0)
            sink_->advance(1.0);
        sink_->end(true, std::vector<Figure>(figures));
        sink_ = nullptr;
    }

  private:
    ProgressSink* sink_;
    double last_ = 0.0;
};

}  // namespace lapdeform::detail
