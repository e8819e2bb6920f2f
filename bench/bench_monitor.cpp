// The health monitor's push path (gyrf-monitor.h): ns per sample per axis,
// window ends, tests and fault checks included, for 1, 3 and 6 axes over
// 2e6 samples at 100 Hz (5.6 h: the B and K tests' clusters close too); and,
// beside it in the same run, a scalar hand loop doing the least a monitor
// must: each axis's three cluster sums closed into squared differences.
// Target: <= 50 ns per sample per axis. Usage: build/bench/bench-monitor.
#include <gyrf/gyrf.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

constexpr std::size_t kSamples = 2000000;

std::vector<double> noise(std::size_t axes)
{
    std::vector<double> v(kSamples * axes);
    std::uint64_t x = 7;
    for (double &s : v) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        s = (static_cast<double>(x >> 11) * 0x1.0p-53 - 0.5) * 0.035;
    }
    return v;
}

void BM_monitor_push(benchmark::State &state)
{
    const auto axes = static_cast<std::size_t>(state.range(0));
    const std::vector<double> v = noise(axes);
    std::vector<gyrf_monitor_axis> a(axes);
    for (gyrf_monitor_axis &x : a) {
        x = gyrf_monitor_axis{};
        x.struct_size = sizeof x;
        x.noise_density = 1e-3;
        x.bias_instability = 5e-4;
        x.random_walk = 2e-4;
        x.full_scale = 1.0;
    }
    gyrf_monitor_config c{};
    c.struct_size = sizeof c;
    c.rate_hz = 100.0;
    for (auto _ : state) {
        state.PauseTiming();
        gyrf_monitor *m = nullptr;
        gyrf_monitor_create(&m, &c, a.data(), axes);
        state.ResumeTiming();
        for (std::size_t i = 0; i < kSamples; ++i)
            gyrf_monitor_push(m, static_cast<std::int64_t>(i) * 10000000, v.data() + i * axes);
        state.PauseTiming();
        gyrf_monitor_destroy(m);
        state.ResumeTiming();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kSamples * axes));
}

void BM_hand_loop(benchmark::State &state)
{
    const auto axes = static_cast<std::size_t>(state.range(0));
    const std::vector<double> v = noise(axes);
    const std::size_t m[3] = {1, 512, 1024};
    for (auto _ : state) {
        std::vector<double> sum(axes * 3, 0.0), first(axes * 3, 0.0), acc(axes * 3, 0.0);
        std::vector<std::size_t> k(axes * 3, 0), half(axes * 3, 0);
        for (std::size_t i = 0; i < kSamples; ++i)
            for (std::size_t a = 0; a < axes; ++a)
                for (std::size_t t = 0; t < 3; ++t) {
                    const std::size_t j = a * 3 + t;
                    sum[j] += v[i * axes + a];
                    if (++k[j] == m[t]) {
                        const double mean = sum[j] / static_cast<double>(m[t]);
                        if (half[j]) {
                            const double d = mean - first[j];
                            acc[j] += d * d;
                        } else {
                            first[j] = mean;
                        }
                        half[j] ^= 1;
                        k[j] = 0;
                        sum[j] = 0.0;
                    }
                }
        benchmark::DoNotOptimize(acc.data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kSamples * axes));
}

} // namespace

BENCHMARK(BM_monitor_push)->Arg(1)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hand_loop)->Arg(1)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
