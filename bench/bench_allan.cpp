// Benchmarks of the Allan analysis through the public C API (Google Benchmark).
// Figures are only meaningful as ratios within one run: bench/run.sh runs this
// and the numpy baseline (bench/numpy_oadev.py) back to back.
#include <gyrf/gyrf.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

std::vector<double> white_plus_walk(std::size_t n)
{
    std::mt19937_64 rng(42);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> y(n);
    double w = 0.0;
    for (auto &v : y) {
        w += 1e-4 * g(rng);
        v = 0.3 + 0.05 * g(rng) + w;
    }
    return y;
}

const std::vector<double> &data(std::size_t n)
{
    static std::vector<double> big = white_plus_walk(10000000);
    static std::vector<double> small;
    if (n <= big.size())
        return big; // callers use the first n samples
    small = white_plus_walk(n);
    return small;
}

// OADEV with confidence intervals (noise identification + Greenhall EDF) at
// octave taus, as `gyrf allan` computes by default.
// The default analysis of the first n samples, once per iteration, on one handle.
void octave_analyses(benchmark::State &state, std::size_t n)
{
    const std::vector<double> &y = data(n);
    gyrf_allan *a = nullptr;
    gyrf_allan_create(&a);
    for (auto _ : state) {
        if (gyrf_allan_compute(a, y.data(), n, 100.0) != GYRF_OK)
            state.SkipWithError(gyrf_allan_last_error(a));
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
    gyrf_allan_destroy(a);
}

void BM_oadev_octave_with_ci(benchmark::State &state)
{
    octave_analyses(state, static_cast<std::size_t>(state.range(0)));
}
BENCHMARK(BM_oadev_octave_with_ci)->Arg(100000)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// One octave analysis of a short record (deviations, intervals, noise
// identification, the IEEE 952 noise-term fit), per call over 10,000 calls
// on one handle: what a lot of thousands of short records, or an on-line
// check after every window, pays per call.
void BM_octave_small_record(benchmark::State &state)
{
    octave_analyses(state, static_cast<std::size_t>(state.range(0)));
}
BENCHMARK(BM_octave_small_record)->Arg(200)->Arg(20000)->Unit(benchmark::kMicrosecond)->Iterations(10000);

// Every averaging factor up to T/10 (the default range, m = 1..n/10) on 1e5
// and 1e6 samples (the latter ~1e5 taus, 9e10 squared differences: 74 s
// before the eight-factor blocks and the shared B1 deviations, 8.4 s with
// them on 2 cores).
void BM_oadev_all_taus(benchmark::State &state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::vector<double> &y = data(n);
    gyrf_allan *a = nullptr;
    gyrf_allan_create(&a);
    gyrf_allan_set_param(a, GYRF_ALLAN_PARAM_TAUS, GYRF_ALLAN_TAUS_ALL);
    for (auto _ : state)
        gyrf_allan_compute(a, y.data(), n, 100.0);
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
    gyrf_allan_destroy(a);
}
BENCHMARK(BM_oadev_all_taus)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1);

// The streaming accumulator over 1e8 samples (11.6 days at 100 Hz), fed as
// 100 blocks of 1e6 (the data repeat; the accumulator does the full work).
void BM_stream_octave(benchmark::State &state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::vector<double> &y = data(1000000);
    for (auto _ : state) {
        gyrf_allan_stream *s = nullptr;
        gyrf_allan_stream_create(&s, 100.0, 24);
        for (std::size_t done = 0; done < n; done += 1000000)
            gyrf_allan_stream_push(s, y.data(), 1000000);
        double dev[32];
        size_t count = 0;
        gyrf_allan_stream_result(s, nullptr, dev, nullptr, 32, &count);
        benchmark::DoNotOptimize(dev[0]);
        gyrf_allan_stream_destroy(s);
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
}
BENCHMARK(BM_stream_octave)->Arg(100000000)->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace

BENCHMARK_MAIN();
