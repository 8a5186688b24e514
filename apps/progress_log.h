#pragma once
// The driver's lines on stderr: its commands' own lines and the library's phases among them,
// printed by the library's printer (lapdeform/progress_printer.h).

#include <lapdeform/progress_printer.h>

namespace lapdeform::cli {

/// The printer on stderr, with the bar when stderr is a terminal (`isatty(2)`); `--quiet`
/// silences all but warnings.
class Log : public ProgressPrinter
{
  public:
    explicit Log(bool quiet);
};

}  // namespace lapdeform::cli
