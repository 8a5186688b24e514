#include "progress_log.h"

#include <iostream>
#include <unistd.h>

namespace lapdeform::cli {

namespace {

ProgressPrinterOptions on_stderr(bool quiet)
{
    ProgressPrinterOptions o;
    o.quiet = quiet;
    o.terminal = isatty(STDERR_FILENO) == 1;
    return o;
}

}  // namespace

Log::Log(bool quiet) : ProgressPrinter(std::cerr, on_stderr(quiet)) {}

}  // namespace lapdeform::cli
