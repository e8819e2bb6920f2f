// The all-tau OADEV sums by FFT (allan/all_tau) against the direct sums,
// computed here in long double term by term (the definition, NIST SP 1065
// eq. 11): every factor the FFT path keeps (estimated error <= its
// tolerance) within 1e-9 relative, on a real MEMS gyro recording (the
// bundled MPU-6050 file: integer counts, a bias of -430 LSB), a real OCXO
// record (tests/reference/allan/ocxo) and records whose drift makes the
// cancellation hardest: a random walk of the rate, a ramp on a bias, an
// angle input on a steep line. Where the estimate refuses a factor (the
// shortest factors of a random walk) the caller sums it directly: the test
// checks that such refusals stay few and that the random walk has some.
#include "allan/all_tau.hpp"
#include "allan/statistics.hpp"

#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <csetjmp>

extern "C" {
#include <cmocka.h>
}

using gyrf::core::AllTauSums;
using gyrf::core::AngleSeries;
using gyrf::core::kAllTauTolerance;

namespace {

struct Outcome {
    double worst = 0.0;        // largest relative difference among kept factors
    std::size_t refused = 0;   // factors left to the direct sums
};

Outcome compare(const AngleSeries &x, std::size_t M, const char *what)
{
    const AllTauSums fast = gyrf::core::oadev_sums_all(x, M);
    Outcome o;
    const std::size_t N = x.size();
    for (std::size_t m = 1; m <= M; ++m) {
        long double direct = 0.0L;
        for (std::size_t i = 0; i + 2 * m < N; ++i) {
            const long double d = static_cast<long double>(x[i + 2 * m]) - 2.0L * x[i + m] + x[i];
            direct += d * d;
        }
        if (!(fast.rel_error[m] <= kAllTauTolerance)) {
            ++o.refused;
            continue;
        }
        const double rel = static_cast<double>(std::abs((fast.sum[m] - direct) / direct));
        if (!(rel <= o.worst))
            o.worst = rel;
    }
    std::printf("# %s: N %zu, M %zu: worst relative difference %.2g, %zu factors left to the direct sums\n", what, N, M,
                o.worst, o.refused);
    return o;
}

AngleSeries angle_of(const std::vector<double> &rate, double tau0)
{
    AngleSeries x;
    gyrf::core::rate_to_angle(rate.data(), rate.size(), tau0, x);
    return x;
}

// Column `column` of the bundled MPU-6050 recording (data/, header row "ax,ay,az,gx,gy,gz").
std::vector<double> mpu6050_column(int column)
{
    gzFile f = gzopen(GYRF_DATA_DIR "/mpu6050-imucal-7min.csv.gz", "rb");
    assert_non_null(f);
    std::vector<double> out;
    char line[256];
    bool header = false;
    while (gzgets(f, line, sizeof line)) {
        if (!header) {
            header = std::strncmp(line, "ax,", 3) == 0;
            continue;
        }
        const char *p = line;
        for (int c = 0; c < column && p; ++c) {
            p = std::strchr(p, ',');
            if (p)
                ++p;
        }
        assert_non_null(p);
        out.push_back(std::strtod(p, nullptr));
    }
    gzclose(f);
    return out;
}

void test_real_gyro(void **)
{
    const std::vector<double> gx = mpu6050_column(3);
    assert_true(gx.size() > 40000);
    const AngleSeries x = angle_of(gx, 0.01);
    const Outcome o = compare(x, x.size() / 10, "MPU-6050 gx (real, integer counts)");
    assert_true(o.worst <= 1e-9);
    assert_true(o.refused <= x.size() / 1000);
}

void test_real_ocxo(void **)
{
    std::FILE *f = std::fopen(GYRF_REFERENCE_DIR "/ocxo/ocxo_frequency.txt", "r");
    assert_non_null(f);
    std::vector<double> y;
    char line[256];
    while (std::fgets(line, sizeof line, f))
        if (line[0] != '#')
            y.push_back((std::strtod(line, nullptr) - 1e7) / 1e7);
    std::fclose(f);
    assert_true(y.size() > 19000);
    const AngleSeries x = angle_of(y, 1.0);
    const Outcome o = compare(x, x.size() / 10, "OCXO (real)");
    assert_true(o.worst <= 1e-9);
    assert_true(o.refused <= x.size() / 1000);
}

void test_drifting_records(void **)
{
    std::mt19937_64 rng(20261225);
    std::normal_distribution<double> normal;
    const std::size_t n = 30000;
    std::vector<double> walk(n), ramp(n), white(n);
    double w = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        w += normal(rng);
        walk[k] = 1e-3 * normal(rng) + w;                                 // rate random walk, little white
        ramp[k] = 250.0 + normal(rng) + 1e-3 * static_cast<double>(k);    // bias + white + ramp
        white[k] = normal(rng);
    }
    const Outcome o_walk = compare(angle_of(walk, 0.01), n / 10, "rate random walk");
    assert_true(o_walk.worst <= 1e-9);
    assert_true(o_walk.refused >= 1);      // the estimate sees the shortest factors' cancellation
    assert_true(o_walk.refused <= n / 300);
    const Outcome o_ramp = compare(angle_of(ramp, 0.01), n / 10, "bias + white + ramp");
    assert_true(o_ramp.worst <= 1e-9);
    assert_true(o_ramp.refused == 0);
    const Outcome o_white = compare(angle_of(white, 0.01), n / 2 - 1, "white, every factor to N/2");
    assert_true(o_white.worst <= 1e-9);
    // Near N/2 the terms are few and the record's ends are most of the full
    // correlation: there the estimate sends factors to the direct sums
    // (cheap: N - 2m terms each).
    assert_true(o_white.refused <= n / 20);
    // An angle input on a steep line (no mean removed before the sums).
    AngleSeries line(n + 1);
    double a = 0.0;
    for (std::size_t k = 0; k <= n; ++k) {
        line[k] = 1e3 + 0.5 * static_cast<double>(k) + a;
        a += 1e-3 * normal(rng);
    }
    const Outcome o_line = compare(line, n / 10, "angle on a steep line");
    assert_true(o_line.worst <= 1e-9);
}

// Short records (every factor to (N - 1) / 2, the divide and conquer's
// smallest sizes), a constant record (every sum zero: nothing may be kept as
// an FFT sum) and a record at the library's input bound (1e150: the products
// overflow, and no overflowed sum may be kept).
void test_edges(void **)
{
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    for (std::size_t n : {2u, 3u, 4u, 5u, 17u, 130u, 257u, 1000u}) {
        std::vector<double> y(n);
        for (double &v : y)
            v = normal(rng);
        const AngleSeries x = angle_of(y, 1.0);
        const Outcome o = compare(x, (x.size() - 1) / 2, ("white, N = " + std::to_string(x.size())).c_str());
        assert_true(o.worst <= 1e-9);
    }
    const AngleSeries flat = angle_of(std::vector<double>(5000, 3.0), 0.01);
    const AllTauSums zero = gyrf::core::oadev_sums_all(flat, 500);
    for (std::size_t m = 1; m <= 500; ++m)
        assert_false(zero.rel_error[m] <= kAllTauTolerance);
    std::vector<double> huge(5000);
    for (double &v : huge)
        v = 1e150 * normal(rng);
    AngleSeries big(huge.size() + 1);
    big[0] = 0.0;
    for (std::size_t k = 0; k < huge.size(); ++k)
        big[k + 1] = big[k] + huge[k];
    const AllTauSums overflowed = gyrf::core::oadev_sums_all(big, 500);
    for (std::size_t m = 1; m <= 500; ++m)
        if (overflowed.rel_error[m] <= kAllTauTolerance)
            assert_true(std::isfinite(overflowed.sum[m]));
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_gyro),
        cmocka_unit_test(test_real_ocxo),
        cmocka_unit_test(test_drifting_records),
        cmocka_unit_test(test_edges),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
