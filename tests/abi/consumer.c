/* A tiny C program that uses libgyrf as an outside user would: identify an
 * AR(1) drift from a deterministic series and print the model. */
#include <gyrf/gyrf.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

int main(void)
{
    static double x[2000];
    unsigned long s = 12345u;
    double z = 0.0;
    for (int k = 0; k < 2000; ++k) { /* AR(1), a = 0.8, uniform innovations */
        s = s * 1103515245u + 12345u;
        z = 0.8 * z + ((double)((s >> 8) % 10000u) / 10000.0 - 0.5);
        x[k] = z;
    }
    if (strcmp(gyrf_version_string(), GYRF_VERSION_STRING) != 0)
        return 1;
    gyrf_ar *ar = NULL;
    if (gyrf_ar_create(&ar) != GYRF_OK)
        return 1;
    gyrf_ar_set_param(ar, GYRF_AR_PARAM_ORDER, 1);
    gyrf_status st = gyrf_ar_identify(ar, x, 2000, 100.0);
    if (st != GYRF_OK) {
        fprintf(stderr, "%s: %s\n", gyrf_strerror(st), gyrf_ar_last_error(ar));
        return 1;
    }
    double a = 0;
    size_t n = 0;
    gyrf_ar_get_array(ar, GYRF_AR_COEF, &a, 1, &n);
    printf("libgyrf %s: AR(1) a = %.3f\n", gyrf_version_string(), a);
    gyrf_ar_destroy(ar);
    return fabs(a - 0.8) < 0.05 ? 0 : 1;
}
