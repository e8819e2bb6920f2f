/* Helpers for the API tests: read fixture series (CSV with one header line)
 * and expected-value files (`key v1 v2 ...` lines) made by
 * tests/fixtures/make_fixtures.py. */
#ifndef GYRF_TEST_FIXTURE_H
#define GYRF_TEST_FIXTURE_H

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef GYRF_FIXTURE_DIR
#error "GYRF_FIXTURE_DIR must be defined by the build"
#endif

/* Reads column col (0-based) of a comma-separated fixture; returns a malloc'd
 * array (caller frees) and its length in *n; NULL on failure. */
static inline double *fixture_column(const char *name, int col, size_t *n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", GYRF_FIXTURE_DIR, name);
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    size_t cap = 1024, len = 0;
    double *v = malloc(cap * sizeof *v);
    char line[4096];
    int header = 1;
    while (fgets(line, sizeof line, f)) {
        if (header) {
            header = 0;
            continue;
        }
        char *p = line;
        for (int c = 0; c < col && p; ++c) {
            p = strchr(p, ',');
            if (p)
                ++p;
        }
        if (!p)
            continue;
        if (len == cap) {
            cap *= 2;
            v = realloc(v, cap * sizeof *v);
        }
        v[len++] = strtod(p, NULL);
    }
    fclose(f);
    *n = len;
    return v;
}

/* Reads up to max values of `key` from an expected-value file into out;
 * returns how many were read (0 if the key is missing). */
static inline size_t fixture_expected(const char *name, const char *key, double *out, size_t max)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", GYRF_FIXTURE_DIR, name);
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    char line[8192];
    size_t got = 0;
    const size_t klen = strlen(key);
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, key, klen) != 0 || line[klen] != ' ')
            continue;
        char *p = line + klen;
        char *end;
        while (got < max) {
            double d = strtod(p, &end);
            if (end == p)
                break;
            out[got++] = d;
            p = end;
        }
        break;
    }
    fclose(f);
    return got;
}

static inline double fixture_scalar(const char *name, const char *key)
{
    double v = NAN;
    fixture_expected(name, key, &v, 1);
    return v;
}

/* |a - b| <= rel * max(|a|, |b|) (or both tiny). */
static inline int close_rel(double a, double b, double rel)
{
    const double scale = fmax(fabs(a), fabs(b));
    return fabs(a - b) <= rel * scale || fabs(a - b) < 1e-300;
}

#endif
