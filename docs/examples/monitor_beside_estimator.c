/* The health monitor beside an estimator, on the same samples: the
 * estimator filters the gyro's drift; the monitor checks, at no more than
 * tens of ns a sample, that the gyro is still the one whose noise terms
 * the estimator was tuned with (docs/monitor.md). Built and run as the test
 * `example-monitor`: a simulated gyro whose white noise doubles after an
 * hour; the program exits 0 when the monitor flags it and the estimator took
 * every sample. In a navigation stack the samples come from the driver and the
 * baseline from `gyrf imu`'s imu_params.json (gyrf_monitor_create_json). */
#include <gyrf/gyrf.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

static double gauss(uint64_t *s)
{
    /* Box-Muller over a 64-bit LCG: enough for an example */
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    double u1 = ((double)(*s >> 11) + 0.5) * 0x1.0p-53;
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    double u2 = (double)(*s >> 11) * 0x1.0p-53;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

int main(void)
{
    const double rate = 100.0, n = 1e-3;  /* N in rad/s/sqrt(Hz): the baseline */
    /* The estimator: a first-order drift model (the paper's AR(1)). */
    const double a = 0.999, q = 1e-10, r = n * n * rate;
    gyrf_estimator *est = NULL;
    if (gyrf_create(&est, GYRF_METHOD_KF, 1, &a, 1, &q, &r, rate, 0) != GYRF_OK)
        return 1;
    /* The monitor: the terms the estimator was tuned with (or the JSON). */
    gyrf_monitor_axis axis = {0};
    axis.struct_size = sizeof axis;
    axis.name = "gyro_z";
    axis.noise_density = n;
    gyrf_monitor_config cfg = {0};
    cfg.struct_size = sizeof cfg;
    cfg.rate_hz = rate;
    gyrf_monitor *mon = NULL;
    if (gyrf_monitor_create(&mon, &cfg, &axis, 1) != GYRF_OK) {
        fprintf(stderr, "%s\n", gyrf_monitor_open_error());
        return 1;
    }
    uint64_t seed = 42;
    int flagged = 0;
    gyrf_state state = {0};
    state.struct_size = sizeof state;
    for (long k = 0; k < (long)(2 * 3600 * rate); ++k) {
        const double sd = (k < (long)(3600 * rate) ? 1.0 : 2.0) * n * sqrt(rate);
        const double y = sd * gauss(&seed); /* bias removed, as the estimator's model wants */
        const double t = (double)k / rate;
        /* The same sample to both: the estimator, then the monitor (RT-safe). */
        gyrf_push_sample(est, t, &y);
        gyrf_monitor_push(mon, (int64_t)k * 10000000, &y);
        gyrf_monitor_event ev[8];
        size_t count = 0;
        gyrf_monitor_take_events(mon, ev, 8, &count, NULL);
        for (size_t i = 0; i < count; ++i)
            if (ev[i].kind == GYRF_MONITOR_EVENT_VERDICT && ev[i].verdict == GYRF_MONITOR_DEGRADED && !flagged) {
                flagged = 1;
                /* Here a stack would widen the estimator's noise (r) by
                 * factor^2, raise a health flag, or fall back to another IMU. */
                printf("t = %.0f s: %s N degraded x%.2f\n", ev[i].t_s, gyrf_monitor_axis_name(mon, 0), ev[i].value);
            }
    }
    gyrf_estimate(est, 0, &state);
    printf("drift estimate %.2e rad/s after %llu samples\n", state.drift, (unsigned long long)state.samples);
    gyrf_monitor_destroy(mon);
    gyrf_destroy(est);
    return flagged && state.samples == (uint64_t)(2 * 3600 * rate) && fabs(state.drift) < 0.01 ? 0 : 1;
}
