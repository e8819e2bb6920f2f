/* gyrf_recording (gyrf-recording.h) and gyrf_lot_units (gyrf-lot.h) through
 * the C API, on files this test writes with the C library's own stdio and
 * zlib: every value equal to what strtod makes of its text, the line of every
 * sample as counted here, the preamble and header as written, a time
 * column's gap and missing samples as planted, a gzip stream cut short read
 * to its last whole line with a note, and each refusal's status and message
 * (naming the file and the line or offset). Then a lot's folder tree with a
 * symlink loop, a ROS 2 bag folder, hidden entries and a list file. */
#include <gyrf/gyrf.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

static char dir[256];

static const char *path_of(const char *name)
{
    static char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

static void write_file(const char *name, const char *text)
{
    FILE *f = fopen(path_of(name), "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static gyrf_recording *open_ok(const char *name, const char *columns, const char *time_column)
{
    gyrf_recording_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.columns = columns;
    o.time_column = time_column;
    gyrf_recording *r = NULL;
    const gyrf_status st = gyrf_recording_open(&r, path_of(name), &o);
    if (st != GYRF_OK)
        fail_msg("%s: %s", name, gyrf_recording_open_error());
    return r;
}

/* A status and a message holding `text`. */
static void expect_refused(const char *name, const gyrf_recording_options *o, gyrf_status want, const char *text)
{
    gyrf_recording *r = (gyrf_recording *)0x1;
    const gyrf_status st = gyrf_recording_open(&r, path_of(name), o);
    print_message("# %s: %s\n", name, gyrf_recording_open_error());
    assert_int_equal(st, want);
    assert_null(r);
    assert_non_null(strstr(gyrf_recording_open_error(), text));
}

/* Preamble, comments, a quoted header, blank lines: values, lines, names. */
static void test_layout(void **state)
{
    (void)state;
    write_file("layout.csv", "# bench run 3\nFs,200\ngain,0.5\n\"t\",\"gx\",\"gy\"\n"
                             "0.000,1.5e-3,-2\n0.005,0x1.8p-1,7\n\n# a note\n0.010,  -0.25 ,1e2\n0.015,3,4,\n");
    gyrf_recording *r = open_ok("layout.csv", "gx,gy", NULL);
    size_t rows = 0, columns = 0;
    double rate = 0.0;
    int has_time = -1;
    assert_int_equal(gyrf_recording_info(r, &rows, &columns, &rate, &has_time), GYRF_OK);
    assert_int_equal(rows, 4);
    assert_int_equal(columns, 2);
    assert_true(rate == 200.0);
    assert_int_equal(has_time, 0);
    const char *cells[2][4] = {{"1.5e-3", "0x1.8p-1", "-0.25", "3"}, {"-2", "7", "1e2", "4"}};
    for (size_t k = 0; k < 2; ++k) {
        const char *name = NULL;
        int accel = -1;
        const double *v = NULL;
        assert_int_equal(gyrf_recording_column(r, k, &name, &accel, &v), GYRF_OK);
        assert_string_equal(name, k == 0 ? "gx" : "gy");
        assert_int_equal(accel, 0);
        for (size_t i = 0; i < 4; ++i)
            assert_true(v[i] == strtod(cells[k][i], NULL));
    }
    const size_t lines[4] = {5, 6, 9, 10};
    for (size_t i = 0; i < 4; ++i) {
        size_t line = 0;
        assert_int_equal(gyrf_recording_line(r, i, &line), GYRF_OK);
        assert_int_equal(line, lines[i]);
    }
    size_t line = 0;
    assert_int_equal(gyrf_recording_line(r, 4, &line), GYRF_E_INVALID_ARG);
    const char *key = NULL, *value = NULL;
    assert_int_equal(gyrf_recording_preamble(r, 0, &key, &value), GYRF_OK);
    assert_string_equal(key, "Fs");
    assert_string_equal(value, "200");
    assert_int_equal(gyrf_recording_preamble(r, 1, &key, &value), GYRF_OK);
    assert_string_equal(key, "gain");
    assert_string_equal(value, "0.5");
    assert_int_equal(gyrf_recording_preamble(r, 2, &key, &value), GYRF_E_INVALID_ARG);
    size_t cells_n = 0;
    assert_int_equal(gyrf_recording_header(r, 0, NULL, &cells_n), GYRF_OK);
    assert_int_equal(cells_n, 3);
    const char *h = NULL;
    assert_int_equal(gyrf_recording_header(r, 1, &h, NULL), GYRF_OK);
    assert_string_equal(h, "gx");
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    assert_int_equal(gyrf_recording_stamp_quality(r, &q, NULL, 0, NULL), GYRF_E_NOT_ENOUGH_DATA);
    gyrf_recording_close(r);
}

/* A time column at 100 Hz with 5 samples lost after row 600; accelerometer
 * columns scaled and flagged; 300,000 rows through the block reader (several
 * blocks), a comment line every 50,000 rows moving the lines on. */
static void test_time_and_blocks(void **state)
{
    (void)state;
    FILE *f = fopen(path_of("timed.csv"), "wb");
    assert_non_null(f);
    fputs("t,gx,ax\n", f);
    const size_t n = 300000;
    size_t k = 0;
    for (size_t i = 0; i < n; ++i) {
        if (i > 0 && i % 50000 == 0)
            fputs("# marker\n", f);
        k += i == 601 ? 6 : 1;
        fprintf(f, "%.6f,%zu,%zu\n", (double)(k - 1) * 0.01, i % 97, i % 89);
    }
    fclose(f);
    gyrf_recording_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.columns = "gx";
    o.accel_columns = "ax";
    o.time_column = "t";
    o.scale = 0.5;
    o.accel_scale = 9.80665;
    gyrf_recording *r = NULL;
    assert_int_equal(gyrf_recording_open(&r, path_of("timed.csv"), &o), GYRF_OK);
    size_t rows = 0, columns = 0;
    int has_time = 0;
    gyrf_recording_info(r, &rows, &columns, NULL, &has_time);
    assert_int_equal(rows, n);
    assert_int_equal(columns, 2);
    assert_int_equal(has_time, 1);
    const double *gx = NULL, *ax = NULL, *t = NULL;
    int accel = -1;
    gyrf_recording_column(r, 0, NULL, &accel, &gx);
    assert_int_equal(accel, 0);
    gyrf_recording_column(r, 1, NULL, &accel, &ax);
    assert_int_equal(accel, 1);
    const char *tname = NULL;
    gyrf_recording_time(r, &t, &tname);
    assert_string_equal(tname, "t");
    size_t bad = 0;
    for (size_t i = 0; i < n; ++i) {
        bad += gx[i] != (double)(i % 97) * 0.5;
        bad += ax[i] != (double)(i % 89) * 9.80665;
        size_t line = 0;
        gyrf_recording_line(r, i, &line);
        bad += line != i + 2 + (i / 50000); /* the header, then one marker per 50,000 rows */
    }
    assert_int_equal(bad, 0);
    char text[32];
    snprintf(text, sizeof text, "%.6f", 0.01 * 606.0); /* row 601: the first after the hole */
    assert_true(t[601] == strtod(text, NULL));
    gyrf_stamp_quality q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    gyrf_stamp_hole holes[4];
    size_t nh = 0;
    assert_int_equal(gyrf_recording_stamp_quality(r, &q, holes, 4, &nh), GYRF_OK);
    print_message("# timed.csv: %.9g Hz, %llu gap(s), %llu missing\n", q.rate_hz, (unsigned long long)q.gaps,
                  (unsigned long long)q.missing);
    assert_true(fabs(q.rate_hz - 100.0) < 1e-6);
    assert_int_equal(q.gaps, 1);
    assert_int_equal(q.missing, 5);
    assert_int_equal(nh, 1);
    assert_int_equal(holes[0].index, 601);
    assert_int_equal(holes[0].periods, 5);
    gyrf_recording_close(r);
}

/* gzip written by zlib, cut short: read to its last whole line, with a note. */
static void test_gzip_cut(void **state)
{
    (void)state;
    gzFile g = gzopen(path_of("cut.csv.gz"), "wb6");
    assert_non_null(g);
    gzputs(g, "Fs,100\n");
    for (int i = 0; i < 200000; ++i)
        gzprintf(g, "%d.25\n", i % 1000);
    gzclose(g);
    struct stat st;
    assert_int_equal(stat(path_of("cut.csv.gz"), &st), 0);
    assert_int_equal(truncate(path_of("cut.csv.gz"), st.st_size / 2), 0);
    gyrf_recording *r = open_ok("cut.csv.gz", NULL, NULL);
    size_t rows = 0;
    gyrf_recording_info(r, &rows, NULL, NULL, NULL);
    assert_true(rows > 1000 && rows < 200000);
    const double *v = NULL;
    gyrf_recording_column(r, 0, NULL, NULL, &v);
    size_t bad = 0;
    for (size_t i = 0; i < rows; ++i)
        bad += v[i] != (double)(i % 1000) + 0.25;
    assert_int_equal(bad, 0);
    const char *notes = NULL;
    assert_int_equal(gyrf_recording_notes(r, &notes), GYRF_OK);
    print_message("# %s\n", notes);
    assert_non_null(strstr(notes, "the gzip data end early after line"));
    char want[64];
    snprintf(want, sizeof want, "after line %zu ", rows + 1); /* the preamble, then the rows */
    assert_non_null(strstr(notes, want));
    gyrf_recording_close(r);
}

static void test_refusals(void **state)
{
    (void)state;
    gyrf_recording_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    expect_refused("none.csv", &o, GYRF_E_IO, "none.csv: cannot open: No such file or directory");
    write_file("empty.csv", "");
    expect_refused("empty.csv", &o, GYRF_E_BAD_DATA, "empty.csv: no data rows (the file is empty)");
    write_file("nan.csv", "Fs,100\ngx\n1\n2\n1.2.3\n4\n");
    expect_refused("nan.csv", &o, GYRF_E_BAD_DATA, "nan.csv:5: not a number: \"1.2.3\"");
    write_file("inf.csv", "1\ninf\n");
    expect_refused("inf.csv", &o, GYRF_E_BAD_DATA, "inf.csv:2: not a finite number: \"inf\"");
    write_file("short.csv", "a,b\n1,2\n3\n");
    o.columns = "b";
    expect_refused("short.csv", &o, GYRF_E_BAD_DATA, "short.csv:3: missing column 1 (the row has 1 field)");
    o.columns = "gz";
    expect_refused("short.csv", &o, GYRF_E_INVALID_ARG, "no column named \"gz\" (columns: a, b)");
    o.columns = "a";
    o.time_column = "a";
    expect_refused("short.csv", &o, GYRF_E_INVALID_ARG, "column a is also the time column");
    o.columns = NULL;
    o.time_column = NULL;
    write_file("hole.csv", "a,b\n1,\n2,3\n");
    expect_refused("hole.csv", &o, GYRF_E_BAD_DATA, "hole.csv:2: an empty cell in the first data row");
    write_file("blob.dat", "12\n3\001\n");
    expect_refused("blob.dat", &o, GYRF_E_BAD_DATA, "blob.dat:2: a binary byte (0x01) at offset 4: unknown format");
    write_file("back.csv", "t,x\n0,1\n0.01,2\n0.005,3\n0.02,4\n");
    o.time_column = "t";
    expect_refused("back.csv", &o, GYRF_E_BAD_DATA, "back.csv:4: t: ");
    o.time_column = NULL;
    assert_int_equal(mkfifo(path_of("fifo.csv"), 0600), 0);
    o.regular_file_only = 1;
    expect_refused("fifo.csv", &o, GYRF_E_IO, "fifo.csv: a FIFO, not a regular file");
    o.regular_file_only = 0;
    o.struct_size = sizeof o - 1;
    expect_refused("nan.csv", &o, GYRF_E_INVALID_ARG, "struct_size");
    assert_int_equal(gyrf_recording_open(NULL, "x", NULL), GYRF_E_INVALID_ARG);
}

/* A lot's tree: a/1.csv, a/sub/2.csv.gz, a/sub/up -> .. (a loop), a/.hidden,
 * a/bag (a ROS 2 bag folder), a list naming two files by two names. */
static void test_lot_units(void **state)
{
    (void)state;
    char p[600];
    snprintf(p, sizeof p, "%s/a", dir);
    assert_int_equal(mkdir(p, 0700), 0);
    snprintf(p, sizeof p, "%s/a/sub", dir);
    assert_int_equal(mkdir(p, 0700), 0);
    snprintf(p, sizeof p, "%s/a/bag", dir);
    assert_int_equal(mkdir(p, 0700), 0);
    write_file("a/bag/metadata.yaml", "rosbag2_bagfile_information: {}\n");
    write_file("a/1.csv", "1\n");
    write_file("a/sub/2.csv.gz", "2\n");
    write_file("a/.hidden", "3\n");
    write_file("a/out.csv", "an output\n");
    snprintf(p, sizeof p, "%s/a/sub/up", dir);
    assert_int_equal(symlink("..", p), 0);
    write_file("list.txt", "# units\na/1.csv\n\n./a/1.csv\na/sub/2.csv.gz\n");
    gyrf_lot_units *u = NULL;
    assert_int_equal(gyrf_lot_units_create(&u), GYRF_OK);
    assert_int_equal(gyrf_lot_units_exclude(u, path_of("a/out.csv")), GYRF_OK);
    assert_int_equal(gyrf_lot_units_add(u, path_of("a"), 0), GYRF_OK);
    size_t n = 0;
    gyrf_lot_units_count(u, &n);
    const char *names[] = {"1", "bag", "sub/2"}; /* without .gz, then .csv */
    assert_int_equal(n, 3);
    for (size_t i = 0; i < n; ++i) {
        const char *path = NULL, *name = NULL;
        assert_int_equal(gyrf_lot_units_get(u, i, &path, &name), GYRF_OK);
        print_message("# unit %zu: %s (%s)\n", i, name, path);
        assert_string_equal(name, names[i]);
    }
    const char *notes = NULL;
    gyrf_lot_units_notes(u, &notes);
    print_message("# %s\n", notes);
    assert_non_null(strstr(notes, "a directory already walked (a symlink loop?)"));
    /* The list names 1.csv twice (two names, one file) and 2.csv.gz: all already found. */
    assert_int_equal(gyrf_lot_units_add(u, path_of("list.txt"), 0), GYRF_OK);
    gyrf_lot_units_count(u, &n);
    assert_int_equal(n, 3);
    gyrf_lot_units_notes(u, &notes);
    assert_non_null(strstr(notes, "(the same file): characterised once"));
    assert_int_equal(gyrf_lot_units_add(u, path_of("a/1.csv"), 0), GYRF_E_BAD_DATA); /* a recording is no list */
    assert_non_null(strstr(gyrf_lot_units_last_error(u), "a recording itself is not a list"));
    assert_int_equal(gyrf_lot_units_add(u, path_of("nowhere"), 0), GYRF_E_IO);
    assert_int_equal(gyrf_lot_units_add(u, path_of("nowhere.csv"), 1), GYRF_OK); /* fails when read */
    gyrf_lot_units_count(u, &n);
    assert_int_equal(n, 4);
    const char *name = NULL;
    gyrf_lot_units_get(u, 3, NULL, &name);
    assert_string_equal(name, "nowhere");
    gyrf_lot_units_destroy(u);
}

static int make_dir(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/gyrf-recording-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int remove_dir(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_time_and_blocks),
        cmocka_unit_test(test_gzip_cut),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_lot_units),
    };
    return cmocka_run_group_tests(tests, make_dir, remove_dir);
}
