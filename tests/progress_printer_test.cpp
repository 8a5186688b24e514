// The printer of phases: the bar and the end lines as pure functions, which phases are
// announced, and the bytes a printer writes on a stream that is a terminal and one that is not.

#include <lapdeform/progress_printer.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <sstream>
#include <string>

namespace lapdeform {
namespace {

ProgressPrinterOptions printing(bool quiet, bool terminal)
{
    ProgressPrinterOptions o;
    o.quiet = quiet;
    o.terminal = terminal;
    return o;
}

TEST(ProgressBar, FillsInProportionAndClampsItsFraction)
{
    EXPECT_EQ(progress_bar("graph    ", 0.5, 3.2, 10), "graph    [#####     ]  50%  3 s");
    EXPECT_EQ(progress_bar("", 0.0, 0.0, 4), "[    ]   0%  0 s");
    EXPECT_EQ(progress_bar("", 1.0, 12.0, 4), "[####] 100%  12 s");
    // Out of [0, 1], or not a number: clamped, never a bar longer than its width.
    EXPECT_EQ(progress_bar("", 7.0, 1.0, 4), "[####] 100%  1 s");
    EXPECT_EQ(progress_bar("", -1.0, 1.0, 4), "[    ]   0%  1 s");
    EXPECT_EQ(progress_bar("", std::numeric_limits<double>::quiet_NaN(), 1.0, 4),
              "[    ]   0%  1 s");
    // A cell fills only once its whole share is done.
    EXPECT_EQ(progress_bar("", 0.249, 0.0, 4), "[    ]  24%  0 s");
    EXPECT_EQ(progress_bar("", 0.25, 0.0, 4), "[#   ]  25%  0 s");
}

TEST(ProgressBar, EndLinesListTheFigures)
{
    EXPECT_EQ(end_line("graph    ", {{"surface points", 14.0}, {"edges", 3.0}}, 2.1),
              "graph    14 surface points, 3 edges in 2.10 ms");
    EXPECT_EQ(end_line("refine   ", {{"last step", 0.00125}}, 1500.0),
              "refine   0.00125 last step in 1.500 s");
    EXPECT_EQ(end_line("basis    ", {}, 1.0), "basis    done in 1.00 ms");
    // Integers in full, however many digits; the others with six significant digits.
    EXPECT_EQ(end_line("", {{"non-zeros", 123456789.0}, {"ratio", 2.0 / 3.0}}, 1.0),
              "123456789 non-zeros, 0.666667 ratio in 1.00 ms");
}

TEST(ProgressPrinter, AnnouncesPhasesFromTheirThresholds)
{
    EXPECT_FALSE(announced(Phase::Graph, kAnnouncedGraphVertices - 1));
    EXPECT_TRUE(announced(Phase::Graph, kAnnouncedGraphVertices));
    EXPECT_FALSE(announced(Phase::Analysis, kAnnouncedAnalysisNonZeros - 1));
    EXPECT_TRUE(announced(Phase::Analysis, kAnnouncedAnalysisNonZeros));
    EXPECT_FALSE(announced(Phase::Factorization, kAnnouncedNonZeros - 1));
    EXPECT_TRUE(announced(Phase::Factorization, kAnnouncedNonZeros));
    EXPECT_FALSE(announced(Phase::Basis, kAnnouncedUnknowns - 1));
    EXPECT_TRUE(announced(Phase::Basis, kAnnouncedUnknowns));
    EXPECT_TRUE(announced(Phase::Scheme, 1)); // a row of a comparison's table
    for (const Phase p : {Phase::Refinement, Phase::Volume, Phase::Comparison, Phase::Frames})
        EXPECT_FALSE(announced(p, std::numeric_limits<std::int64_t>::max())) << to_string(p);
}

TEST(ProgressPrinter, PrintsTheLongPhasesAndAGraphsFiguresWithoutCarriageReturns)
{
    std::ostringstream out;
    ProgressPrinter printer(out);
    printer.begin(Phase::Graph, kAnnouncedGraphVertices);
    printer.advance(0.5);
    printer.advance(1.0);
    printer.end(true, {{"surface points", 10000.0}});
    printer.begin(Phase::Analysis, 10); // small: quiet
    printer.advance(1.0);
    printer.end(true, {{"unknowns", 10.0}});
    printer.begin(Phase::Factorization, kAnnouncedNonZeros);
    printer.end(false, {}); // failed: its begin line, no end line
    const std::string text = out.str();
    EXPECT_EQ(text.find('\r'), std::string::npos);
    EXPECT_EQ(text.rfind("graph    building the volumetric graph of 10000 vertices\n"
                         "graph    10000 surface points in ",
                         0),
              0u)
        << text;
    EXPECT_EQ(text.find("analysis"), std::string::npos) << text;
    EXPECT_NE(text.find("factor   factorising a system of 300000 non-zeros\n"), std::string::npos)
        << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3) << text;
}

TEST(ProgressPrinter, QuietKeepsOnlyWarnings)
{
    std::ostringstream out;
    ProgressPrinter quiet(out, printing(true, true));
    quiet.begin(Phase::Graph, kAnnouncedGraphVertices);
    quiet.advance(1.0);
    quiet.end(true, {{"edges", 1.0}});
    quiet.line("load     ...");
    EXPECT_EQ(out.str(), "");
    quiet.warning("--clamp: nothing to clamp");
    EXPECT_EQ(out.str(), "warning: --clamp: nothing to clamp\n");
}

TEST(ProgressPrinter, ATerminalsBarIsClearedForEachLineAndDrawnAgain)
{
    std::ostringstream out;
    ProgressPrinterOptions o = printing(false, true);
    o.bar_delay_seconds = 0.0; // draw at once, at every advance
    o.bar_interval_seconds = 0.0;
    o.bar_width = 4;
    {
        ProgressPrinter printer(out, o);
        printer.begin(Phase::Frames, 8); // never announced: the bar alone
        printer.advance(0.5);
        printer.line("deform   pose 4/8");
        printer.advance(0.75);
    } // the destructor clears the bar left drawn
    const std::string half = "\rframes   [##  ]  50%  0 s";
    const std::string blank_half = "\r" + std::string(half.size() - 1, ' ') + "\r";
    const std::string most = "\rframes   [### ]  75%  0 s";
    const std::string blank_most = "\r" + std::string(most.size() - 1, ' ') + "\r";
    EXPECT_EQ(out.str(), half + blank_half + "deform   pose 4/8\n" + half + most + blank_most);
}

TEST(ProgressPrinter, NoBarUntilItsDelayHasPassed)
{
    std::ostringstream out;
    ProgressPrinter printer(out, printing(false, true)); // the default delay: 1 s
    printer.begin(Phase::Frames, 8);
    printer.advance(0.5);
    printer.end(true, {});
    EXPECT_EQ(out.str(), "");
}

TEST(ProgressPrinter, NamesEachSchemeOfAComparison)
{
    std::ostringstream out;
    ProgressPrinter printer(out);
    printer.name_schemes({"uniform", "cotan"});
    for (int pass = 0; pass < 2; ++pass)
    {
        printer.begin(Phase::Comparison, 3);
        for (int k = 0; k < 3; ++k)
        {
            printer.begin(Phase::Scheme, 10); // a row of the table, however small
            printer.end(true, {{"handle RMS error", 0.5}});
        }
        printer.end(true, {});
    }
    const std::string text = out.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 12) << text;
    EXPECT_EQ(
        text.rfind(
            "compare  uniform: setting up and posing\ncompare  uniform: 0.5 handle RMS error in ",
            0),
        0u)
        << text;
    EXPECT_NE(text.find("compare  cotan: setting up and posing\n"), std::string::npos) << text;
    // A scheme past the names is numbered from 1.
    EXPECT_NE(text.find("compare  scheme 3: setting up and posing\n"), std::string::npos) << text;
    // Each pass names its schemes from the first again.
    std::size_t runs = 0;
    for (auto at = text.find("uniform: setting"); at != std::string::npos;
         at = text.find("uniform: setting", at + 1))
        ++runs;
    EXPECT_EQ(runs, 2u) << text;
}

}  // namespace
}  // namespace lapdeform
