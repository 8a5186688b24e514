#include <lapdeform/benchmark.h>

#include "detail/address_space.h"

#include <lapdeform/errors.h>
#include <lapdeform/timing.h>

#include <sys/resource.h>

#include <algorithm>
#include <optional>
#include <string>

namespace lapdeform {

namespace {

// Beyond these a run is a mistake in the arguments, not a measurement.
constexpr int kMaxPoses = 10000;
constexpr int kMaxRepetitions = 1000;

constexpr double kKiBPerMiB = 1024.0;

void check_count(const char* field, int value, int max)
{
    if (value < 1 || value > max)
        throw InvalidOption("BenchmarkOptions", field,
                            "must be between 1 and " + std::to_string(max));
}

// The resident set now from /proc/self/statm, if it can be read.
std::optional<double> statm_resident_mib()
{
    const std::optional<std::size_t> bytes = detail::statm_bytes(1);
    if (!bytes)
        return std::nullopt;
    return static_cast<double>(*bytes) / (kKiBPerMiB * kKiBPerMiB);
}

TimeSpread spread(const std::vector<double>& values)
{
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    return {median(values), *lo, *hi};
}

}  // namespace

void validate(const BenchmarkOptions& options)
{
    check_count("poses", options.poses, kMaxPoses);
    check_count("repetitions", options.repetitions, kMaxRepetitions);
}

BenchmarkResult benchmark(const SessionSetup& setup, const HandleTransform& transform,
                          const BenchmarkOptions& options, ProgressSink* progress)
{
    validate(options);
    BenchmarkResult result;
    result.loaded_rss_mib = resident_mib();
    for (int r = 0; r < options.repetitions; ++r)
    {
        auto start = Clock::now();
        Deformer deformer = setup(progress);
        result.setup_ms.push_back(milliseconds_since(start));
        deformer.set_progress(nullptr);
        for (int k = 1; k <= options.poses; ++k)
        {
            const HandleTransform pose = partial_transform(transform, double(k) / options.poses);
            start = Clock::now();
            Positions x = deformer.deform(pose);
            result.pose_ms.push_back(milliseconds_since(start));
            if (!x.allFinite())
                throw SolverError("pose " + std::to_string(k) + " is not finite");
            // Only the very last pose is kept: one kept from an earlier repetition would sit in
            // memory through the next setup and raise the peak that is being measured.
            if (r + 1 == options.repetitions && k == options.poses)
                result.last_pose = std::move(x);
        }
        if (options.on_repetition)
            options.on_repetition({r, result.setup_ms.back(), result.pose_ms.back()});
    }
    // The peak is at least what was resident when the call began, whatever the counters lag.
    result.peak_rss_mib = std::max(peak_resident_mib(), result.loaded_rss_mib);
    result.setup = spread(result.setup_ms);
    result.pose = spread(result.pose_ms);
    return result;
}

BenchmarkResult benchmark(const Mesh& mesh, const ComparisonEdit& edit,
                          const DeformationOptions& deformation, const BenchmarkOptions& options,
                          ProgressSink* progress)
{
    const SessionSetup setup = [&](ProgressSink* sink)
    {
        Deformer deformer(mesh, deformation, sink);
        deformer.set_constraints(edit.handle, edit.fixed, edit.region);
        return deformer;
    };
    return benchmark(setup, edit.transform, options, progress);
}

double peak_resident_mib()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double high_water = static_cast<double>(usage.ru_maxrss) / kKiBPerMiB;
    // The kernel reads its resident counters approximately (per-CPU parts), so the high-water
    // mark can lag what statm shows by some pages; the peak is never below the present.
    return std::max(high_water, statm_resident_mib().value_or(0.0));
}

double resident_mib() { return statm_resident_mib().value_or(peak_resident_mib()); }

}  // namespace lapdeform
