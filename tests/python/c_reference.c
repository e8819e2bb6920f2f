/* The C API's answer on the same input as the Python test, written bit for bit.
 *   c_reference allan IN OUT RATE           -> OUT: tau, dev, ci_low, ci_high, model_dev (each n doubles),
 *                                              then N, B, K fit values, their bounds, BI, worst ratio
 *   c_reference filter IN OUT METHOD N SEED A1 A2 VAR_W VAR_V RATE -> OUT: drift (n doubles)
 * IN and OUT are raw native doubles. */
#include <gyrf/gyrf.h>

#include <stdio.h>
#include <stdlib.h>

static double *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long bytes = ftell(f);
    fseek(f, 0, SEEK_SET);
    *n = (size_t)bytes / sizeof(double);
    double *x = malloc(*n * sizeof *x + 1);
    if (x && fread(x, sizeof *x, *n, f) != *n) { free(x); x = NULL; }
    fclose(f);
    return x;
}

int main(int argc, char **argv)
{
    if (argc < 5) return 2;
    size_t n = 0;
    double *x = read_all(argv[2], &n);
    if (!x) return 2;
    FILE *out = fopen(argv[3], "wb");
    if (!out) return 2;
    if (argv[1][0] == 'a') {
        gyrf_allan *a = NULL;
        if (gyrf_allan_create(&a) != GYRF_OK || gyrf_allan_compute(a, x, n, atof(argv[4])) != GYRF_OK) return 1;
        const gyrf_allan_array keys[5] = {GYRF_ALLAN_TAU, GYRF_ALLAN_DEV, GYRF_ALLAN_CI_LOW, GYRF_ALLAN_CI_HIGH,
                                          GYRF_ALLAN_MODEL_DEV};
        double buf[256];
        for (int k = 0; k < 5; ++k) {
            size_t count = 0;
            if (gyrf_allan_get_array(a, keys[k], buf, 256, &count) != GYRF_OK) return 1;
            fwrite(buf, sizeof *buf, count, out);
        }
        double tail[8];
        for (int t = 0; t < 3; ++t) {
            double sigma;
            int resolved;
            gyrf_allan_noise(a, GYRF_NOISE_FIT, (gyrf_noise_term)(GYRF_NOISE_N + t), &tail[t], &sigma);
            gyrf_allan_noise_bound(a, (gyrf_noise_term)(GYRF_NOISE_N + t), &resolved, &tail[3 + t]);
        }
        gyrf_allan_fit_get(a, GYRF_FIT_BIAS_INSTABILITY, &tail[6]);
        gyrf_allan_fit_get(a, GYRF_FIT_WORST_RATIO, &tail[7]);
        fwrite(tail, sizeof *tail, 8, out);
        gyrf_allan_destroy(a);
    } else {
        if (argc < 12) return 2;
        gyrf_method method;
        if (gyrf_method_from_name(argv[4], &method) != GYRF_OK) return 2;
        const double coef[2] = {atof(argv[7]), atof(argv[8])}, q = atof(argv[9]), r = atof(argv[10]);
        gyrf_estimator *g = NULL;
        if (gyrf_create(&g, method, 1, coef, 2, &q, &r, atof(argv[11]), 0) != GYRF_OK) return 1;
        gyrf_set_param(g, GYRF_PARAM_PARTICLES, atof(argv[5]));
        gyrf_set_param(g, GYRF_PARAM_SEED, atof(argv[6]));
        double *drift = malloc(n * sizeof *drift + 1);
        if (!drift || gyrf_push_block(g, x, n, drift) != GYRF_OK) return 1;
        fwrite(drift, sizeof *drift, n, out);
        free(drift);
        gyrf_destroy(g);
    }
    fclose(out);
    free(x);
    return 0;
}
