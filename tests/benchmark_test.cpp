// The benchmark protocol: R sessions set up anew, each posed P times towards the full transform;
// what is checked is what the figures are made of (counts, order, spreads, the last pose, the
// sinks), never a time's value.

#include "test_meshes.h"

#include <lapdeform/benchmark.h>
#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/progress.h>
#include <lapdeform/shapes.h>
#include <lapdeform/timing.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

namespace lapdeform {
namespace {

using test::vertices_where;

// A bar along x (10 × 1 × 1) bent 30° about the z axis, its left end fixed.
struct BarEdit
{
    Mesh mesh = make_bar(10.0, 1.0, 20, 3).mesh;
    ComparisonEdit edit;

    BarEdit()
    {
        edit.handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 10.0 - 1e-9; });
        edit.fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1e-9; });
        edit.transform = HandleTransform::rotation_about(Vec3::UnitZ(), 30.0, Vec3::Zero());
    }
};

BenchmarkOptions counts(int poses, int repetitions)
{
    BenchmarkOptions o;
    o.poses = poses;
    o.repetitions = repetitions;
    return o;
}

TEST(Benchmark, OneSetupPerRepetitionAndOnePoseTimePerPose)
{
    const BarEdit bar;
    const BenchmarkResult r = benchmark(bar.mesh, bar.edit, DeformationOptions{}, counts(4, 3));
    ASSERT_EQ(r.setup_ms.size(), 3u);
    ASSERT_EQ(r.pose_ms.size(), 12u);
    for (const auto& [times, spread] :
         {std::pair{&r.setup_ms, r.setup}, std::pair{&r.pose_ms, r.pose}})
    {
        EXPECT_EQ(spread.min_ms, *std::min_element(times->begin(), times->end()));
        EXPECT_EQ(spread.max_ms, *std::max_element(times->begin(), times->end()));
        EXPECT_EQ(spread.median_ms, median(*times));
        EXPECT_LE(spread.min_ms, spread.median_ms);
        EXPECT_LE(spread.median_ms, spread.max_ms);
        EXPECT_GE(spread.min_ms, 0.0);
    }
    EXPECT_GT(r.loaded_rss_mib, 0.0);
    EXPECT_GE(r.peak_rss_mib, r.loaded_rss_mib);
}

// The last pose is k/P = 1, the full transform: the same solve as a session of its own gives,
// bit for bit (the same options factor the same matrix in the same order).
TEST(Benchmark, LastPoseIsTheFullTransformsDeformation)
{
    const BarEdit bar;
    DeformationOptions o;
    o.laplacian.weighting = Weighting::Cotangent;
    const BenchmarkResult r = benchmark(bar.mesh, bar.edit, o, counts(3, 2));
    Deformer direct(bar.mesh, o);
    direct.set_constraints(bar.edit.handle, bar.edit.fixed, bar.edit.region);
    const Positions expected = direct.deform(bar.edit.transform);
    ASSERT_EQ(r.last_pose.rows(), static_cast<Eigen::Index>(bar.mesh.n_vertices()));
    ASSERT_EQ(r.last_pose.cols(), 3);
    EXPECT_EQ((r.last_pose - expected).cwiseAbs().maxCoeff(), 0.0);
    // And it is a deformation: the handle has moved.
    EXPECT_GT((r.last_pose - positions(bar.mesh)).cwiseAbs().maxCoeff(), 1.0);
}

TEST(Benchmark, EachRepetitionIsReportedWithItsOwnFigures)
{
    const BarEdit bar;
    std::vector<BenchmarkRepetition> seen;
    BenchmarkOptions o = counts(2, 3);
    o.on_repetition = [&](const BenchmarkRepetition& r) { seen.push_back(r); };
    const BenchmarkResult r = benchmark(bar.mesh, bar.edit, DeformationOptions{}, o);
    ASSERT_EQ(seen.size(), 3u);
    for (int k = 0; k < 3; ++k)
    {
        EXPECT_EQ(seen[k].index, k);
        EXPECT_EQ(seen[k].setup_ms, r.setup_ms[k]);
        EXPECT_EQ(seen[k].last_pose_ms, r.pose_ms[2 * k + 1]);  // the repetition's second pose
    }
}

// The sink hears every setup's phases and none of the poses': a refinement, which reports its
// phase when a sink is set, runs in every pose.
TEST(Benchmark, TheSinkHearsTheSetupsAndNotThePoses)
{
    const BarEdit bar;
    DeformationOptions o;
    o.rotation_iterations = 2;
    ProgressRecord record;
    benchmark(bar.mesh, bar.edit, o, counts(2, 3), &record);
    int factorizations = 0;
    for (const ProgressRecord::Event& e : record.events())
    {
        EXPECT_NE(e.phase, Phase::Refinement);
        factorizations += e.kind == ProgressRecord::Event::Begin && e.phase == Phase::Factorization;
    }
    EXPECT_EQ(factorizations, 3);

    // The same options with a sink during a pose do report the refinement.
    ProgressRecord pose_record;
    Deformer deformer(bar.mesh, o, &pose_record);
    deformer.set_constraints(bar.edit.handle, bar.edit.fixed);
    deformer.deform(bar.edit.transform);
    const auto& events = pose_record.events();
    EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const ProgressRecord::Event& e) {
        return e.phase == Phase::Refinement;
    }));
}

// A front end's own setup is called once per repetition with the sink given, and what it throws
// reaches the caller as thrown.
TEST(Benchmark, SessionSetupIsCalledOncePerRepetitionWithTheSink)
{
    const BarEdit bar;
    ProgressRecord record;
    std::vector<ProgressSink*> sinks;
    const SessionSetup setup = [&](ProgressSink* progress) {
        sinks.push_back(progress);
        Deformer deformer(bar.mesh, DeformationOptions{}, progress);
        deformer.set_constraints(bar.edit.handle, bar.edit.fixed);
        return deformer;
    };
    const BenchmarkResult r = benchmark(setup, bar.edit.transform, counts(1, 4), &record);
    EXPECT_EQ(sinks, std::vector<ProgressSink*>(4, &record));
    EXPECT_EQ(r.pose_ms.size(), 4u);

    struct Refused : InvalidInput
    {
        using InvalidInput::InvalidInput;
    };
    const SessionSetup refusing = [](ProgressSink*) -> Deformer {
        throw Refused("--handle: refused");
    };
    EXPECT_THROW(benchmark(refusing, bar.edit.transform), Refused);
}

TEST(Benchmark, CountsOutOfRangeAreRefusedNamingTheField)
{
    const BarEdit bar;
    int opened = 0;
    const SessionSetup setup = [&](ProgressSink*) -> Deformer {
        ++opened;
        throw InvalidInput("not reached");
    };
    struct Case
    {
        BenchmarkOptions options;
        const char* field;
        const char* reason;
    };
    for (const Case& c : {Case{counts(0, 3), "poses", "must be between 1 and 10000"},
                          Case{counts(10001, 3), "poses", "must be between 1 and 10000"},
                          Case{counts(5, 0), "repetitions", "must be between 1 and 1000"},
                          Case{counts(5, 1001), "repetitions", "must be between 1 and 1000"}})
    {
        SCOPED_TRACE(c.field);
        try
        {
            benchmark(setup, bar.edit.transform, c.options);
            ADD_FAILURE() << "not refused";
        }
        catch (const InvalidOption& e)
        {
            EXPECT_EQ(e.field(), c.field);
            EXPECT_EQ(e.reason(), c.reason);
            EXPECT_EQ(std::string(e.what()),
                      std::string("BenchmarkOptions::") + c.field + ": " + c.reason);
        }
    }
    EXPECT_EQ(opened, 0);  // refused before any session
    EXPECT_NO_THROW(validate(counts(1, 1)));
    EXPECT_NO_THROW(validate(counts(10000, 1000)));
    EXPECT_NO_THROW(validate(BenchmarkOptions{}));
}

// Touching a fresh block raises the resident memory by its size, and the peak is never below
// the current figure. The block is above malloc's largest mmap threshold (32 MiB), so its pages
// are new to the process.
TEST(ResidentMemory, FollowsTouchedPagesAndThePeakBoundsIt)
{
    constexpr std::size_t kBlockMiB = 64;
    constexpr double kSlackMiB = 8.0;  // what else may be freed meanwhile
    const double before = resident_mib();
    EXPECT_GT(before, 0.0);
    EXPECT_GE(peak_resident_mib(), before);
    const auto block = std::make_unique<char[]>(kBlockMiB << 20);
    std::memset(block.get(), 1, kBlockMiB << 20);
    const double after = resident_mib();
    EXPECT_GE(after, before + double(kBlockMiB) - kSlackMiB);
    EXPECT_GE(peak_resident_mib(), after);
    EXPECT_EQ(block[(kBlockMiB << 20) - 1], 1);
}

}  // namespace
}  // namespace lapdeform
