// Allan-family deviations of an angle (phase-like) series (NIST SP 1065,
// section 5.2). Written here rather than taken from a library: no Debian package
// offers them, and they are the product's substance.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "util/default_init.hpp"

namespace gyrf::core {

// An analysis's angle series x_0 .. x_{N-1}: written in full before it is
// read, so growing it zeroes nothing (util/default_init.hpp).
using AngleSeries = UninitDoubles;

// Values pinned to gyrf_allan_stat's.
enum class AllanStat { oadev = 0, adev = 1, mdev = 2, hdev = 3, ohdev = 4, tdev = 5, totdev = 6, mtotdev = 7 };

struct DevPoint {
    double dev = 0.0;
    double count = 0.0;
};

// How the noise terms show in a statistic (noise_terms.cpp's responses).
enum class TermFamily {
    allan,    // AVAR: OADEV, ADEV
    modified, // MVAR
    time,     // TVAR = tau^2/3 MVAR
    hadamard, // HVAR (a ramp cancels)
    total,    // TOTVAR: AVAR with the flicker and random-walk bias of the reflection
};

// How a statistic's equivalent degrees of freedom are found.
struct EdfRule {
    // Greenhall & Riley (2004) for a finite-difference variance: difference
    // order 2 or 3, overlapping or not, modified (inner averages) or not.
    // Else a line edf = b N/m - c per noise type alpha = 2, 1, 0, -1, -2
    // (NIST SP 1065 Tables 7, 8); b = 0 marks a noise type the line does not
    // cover, for which the simple forms of SP 1065 Table 5 are used.
    bool greenhall = true;
    bool overlapping = true;
    bool modified = false;
    double line[5][2] = {};
};

// One statistic: everything that depends on which one it is. A new
// statistic is its gyrf_allan_stat value, its AllanStat value above, and a
// row (with its deviation function) in statistics.cpp.
struct AllanStatInfo {
    AllanStat stat;
    const char *name;        // what the tool and the bindings accept ("oadev")
    const char *description; // one line for help text
    int difference_order;    // 2 (Allan family) or 3 (Hadamard family): which differences the noise
                             // identification takes (lag-1 ACF d_max) and the EDF's order
    std::size_t (*max_factor)(std::size_t N); // largest m for N angle samples (0: none)
    // Deviation at factor m (1 <= m <= max_factor) of angle samples x, period tau0.
    DevPoint (*deviation)(const AngleSeries &x, std::size_t m, double tau0);
    EdfRule edf;
    TermFamily response;
    // Bit k (Q, N, B, K, R = 0..4) set: term k is not read from this
    // statistic although the family's response has it (the estimator's bias
    // for that noise is not corrected).
    unsigned unread_terms = 0;
};

// The row of a statistic value / name, nullptr for none.
const AllanStatInfo *find_allan_stat(int stat);
const AllanStatInfo *find_allan_stat(const char *name);
// The row of a valid AllanStat (never nullptr).
const AllanStatInfo &allan_stat_info(AllanStat stat);

// Angle series from rate samples: x_0 = 0, x_{k+1} = x_k + (y_k - mean) tau0,
// Neumaier-compensated so that the running sum adds no error beyond one
// rounding of each x_k.
// Writes into out (resized to n + 1; reusing its capacity, so repeated calls
// on one handle allocate and touch no new memory).
void rate_to_angle(const double *y, std::size_t n, double tau0, AngleSeries &out);

// Largest averaging factor the statistic accepts for N angle samples (0: none).
std::size_t max_averaging_factor(AllanStat stat, std::size_t N);

// Deviation at averaging factor m (1 <= m <= max_averaging_factor) of angle
// samples x[0..N-1] with sample period tau0. Rate units (TDEV: angle units).
DevPoint allan_deviation(AllanStat stat, const AngleSeries &x, std::size_t m, double tau0);

// Work of another kind that the threads computing the deviations also take
// (the analysis's noise identifications, which need no deviation): run(k)
// for k = 0 .. count - 1, once each, in any thread and any order; each k must
// write only its own results. Given in decreasing cost.
struct SideWork {
    std::size_t count = 0;
    std::function<void(std::size_t)> run;
};

// OADEV at every factor of `factors` (each 1 <= m <= max_averaging_factor),
// in their order: the same sums as allan_deviation, computed eight
// consecutive factors per pass over x (x[i] loaded once for all eight, the
// shifted windows shared), so that an all-tau analysis reads x from memory
// an eighth as often; with `threads` > 1 the passes (and the side work) are
// shared by that many worker threads, each taking the next task not yet
// taken (each writes only its own results). Results agree with
// allan_deviation to rounding (the sums run in another order), whatever the
// threads.
std::vector<DevPoint> oadev_many(const AngleSeries &x, const std::vector<std::size_t> &factors, double tau0,
                                 unsigned threads, const SideWork &side = {});

// allan_deviation(stat, x, m, tau0) at every factor of `factors`, in their
// order, the factors (and the side work) shared by `threads` threads, each
// taking the next task not yet taken (each writes only its own results; the
// same sums as one at a time, bit for bit; threads <= 1: in the calling
// thread). A worker thread that cannot start leaves its tasks to the others;
// an exception in any task is rethrown here.
std::vector<DevPoint> deviations_many(AllanStat stat, const AngleSeries &x,
                                      const std::vector<std::size_t> &factors, double tau0, unsigned threads,
                                      const SideWork &side = {});

// Averaging-factor sets. kind: 0 octave, 1 decade (1-2-4), 2 all, 3 per decade.
std::vector<std::size_t> averaging_factors(int kind, std::size_t max_m, int per_decade);

} // namespace gyrf::core
