// Nanoseconds per particle per step of the particle filters through the public
// API, next to a minimal hand-written SIR loop (the practical limit: same model,
// same resampling rule, nothing else), and KF/UKF per sample. Counters:
// ns_per_particle_step (particle methods) or ns_per_sample.
#include <gyrf/gyrf.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

constexpr std::size_t kSteps = 1000;
const double kA[2] = {0.5235, -0.2411};
const double kQ = 45.0, kR = 0.3;

std::vector<double> measurements()
{
    std::vector<double> y(kSteps);
    std::uint64_t s = 7;
    double z1 = 0, z2 = 0;
    for (auto &v : y) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const double u1 = (static_cast<double>(s >> 11) + 0.5) * 0x1.0p-53;
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const double u2 = (static_cast<double>(s >> 11) + 0.5) * 0x1.0p-53;
        const double g = std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
        const double z = kA[0] * z1 + kA[1] * z2 + std::sqrt(kQ) * g;
        z2 = z1;
        z1 = z;
        v = z + std::sqrt(kR) * std::sin(u1 * 100.0);
    }
    return y;
}

// The filter on the peaked setting (var(w) 45, var(v) 0.3: the collapse guard
// draws PF/RPF from the locally optimal proposal), the same with the guard
// off (the textbook SIR/RPF), or a benign one (var(v) = var(w) = 1: no guard).
enum class Setting { peaked, peaked_sir, benign };

void BM_filter(benchmark::State &state, gyrf_method method, Setting setting = Setting::peaked)
{
    const auto N = static_cast<std::size_t>(state.range(0));
    const std::vector<double> y = measurements();
    std::vector<double> out(kSteps);
    gyrf_estimator *g = nullptr;
    const double one = 1.0;
    const bool benign = setting == Setting::benign;
    gyrf_create(&g, method, 1, kA, 2, benign ? &one : &kQ, benign ? &one : &kR, 10.0, 0);
    if (method >= GYRF_METHOD_PF)
        gyrf_set_param(g, GYRF_PARAM_PARTICLES, static_cast<double>(N));
    if (method >= GYRF_METHOD_PF && setting == Setting::peaked_sir)
        gyrf_set_param(g, GYRF_PARAM_COLLAPSE_GUARD, 0.0);
    for (auto _ : state) {
        gyrf_reset(g);
        gyrf_push_block(g, y.data(), kSteps, out.data());
        benchmark::DoNotOptimize(out.data());
    }
    const double work = static_cast<double>(state.iterations()) * kSteps * (method >= GYRF_METHOD_PF ? N : 1);
    state.counters[method >= GYRF_METHOD_PF ? "ns_per_particle_step" : "ns_per_sample"] =
        benchmark::Counter(work * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    gyrf_destroy(g);
}

// The practical limit: the same SIR filter written as one tight loop (AR(2)
// state in two arrays, log weights, systematic resampling when ESS < N/2),
// with a small inline xorshift generator and Box-Muller.
void BM_minimal_sir(benchmark::State &state)
{
    const auto N = static_cast<std::size_t>(state.range(0));
    const std::vector<double> y = measurements();
    std::vector<double> z1(N), z2(N), lw(N), w(N), n1(N), n2(N);
    std::uint64_t s = 88172645463325252ull;
    auto u01 = [&] {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        return (static_cast<double>(s >> 11) + 0.5) * 0x1.0p-53;
    };
    const double sq = std::sqrt(kQ), inv2r = 0.5 / kR;
    double sink = 0;
    for (auto _ : state) {
        for (std::size_t j = 0; j < N; ++j) {
            z1[j] = 10 * (u01() - 0.5);
            z2[j] = 10 * (u01() - 0.5);
            lw[j] = 0;
        }
        for (std::size_t k = 0; k < kSteps; ++k) {
            double mx = -1e300;
            for (std::size_t j = 0; j < N; j += 2) {
                const double r = std::sqrt(-2 * std::log(u01())), th = 6.283185307179586 * u01();
                for (std::size_t i = j; i < j + 2 && i < N; ++i) {
                    const double g = i == j ? r * std::cos(th) : r * std::sin(th);
                    const double zn = kA[0] * z1[i] + kA[1] * z2[i] + sq * g;
                    z2[i] = z1[i];
                    z1[i] = zn;
                    const double e = y[k] - zn;
                    lw[i] -= e * e * inv2r;
                    mx = lw[i] > mx ? lw[i] : mx;
                }
            }
            double sum = 0, est = 0, sq2 = 0;
            for (std::size_t j = 0; j < N; ++j) {
                w[j] = std::exp(lw[j] - mx);
                sum += w[j];
            }
            for (std::size_t j = 0; j < N; ++j) {
                w[j] /= sum;
                est += w[j] * z1[j];
                sq2 += w[j] * w[j];
            }
            sink += est;
            if (1.0 / sq2 < 0.5 * static_cast<double>(N)) {
                const double u0 = u01() / static_cast<double>(N);
                double cum = w[0];
                std::size_t i = 0;
                for (std::size_t j = 0; j < N; ++j) {
                    const double u = u0 + static_cast<double>(j) / static_cast<double>(N);
                    while (u >= cum && i + 1 < N)
                        cum += w[++i];
                    n1[j] = z1[i];
                    n2[j] = z2[i];
                }
                z1.swap(n1);
                z2.swap(n2);
                std::fill(lw.begin(), lw.end(), 0.0);
            } else {
                for (std::size_t j = 0; j < N; ++j)
                    lw[j] = std::log(w[j]);
            }
        }
    }
    benchmark::DoNotOptimize(sink);
    const double work = static_cast<double>(state.iterations()) * kSteps * N;
    state.counters["ns_per_particle_step"] =
        benchmark::Counter(work * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

} // namespace

BENCHMARK_CAPTURE(BM_filter, kf, GYRF_METHOD_KF)->Arg(1);
BENCHMARK_CAPTURE(BM_filter, ukf, GYRF_METHOD_UKF)->Arg(1);
BENCHMARK_CAPTURE(BM_filter, pf, GYRF_METHOD_PF)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(BM_filter, rpf, GYRF_METHOD_RPF)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(BM_filter, opf, GYRF_METHOD_OPF)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(BM_filter, pf_sir, GYRF_METHOD_PF, Setting::peaked_sir)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(BM_filter, rpf_sir, GYRF_METHOD_RPF, Setting::peaked_sir)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(BM_filter, pf_benign, GYRF_METHOD_PF, Setting::benign)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(BM_filter, rpf_benign, GYRF_METHOD_RPF, Setting::benign)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_minimal_sir)->Arg(100)->Arg(1000)->Arg(10000);

BENCHMARK_MAIN();
