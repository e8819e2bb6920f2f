// One Allan analysis of a record: the averaging factors, the deviation at
// each, the noise type and EDF per tau, the chi-squared intervals, and the
// IEEE 952 noise terms (fit and slope lines). What gyrf_allan_compute and
// gyrf_allan_stream_analyze return; the C API only validates its arguments,
// stores the result and answers the getters.
#pragma once

#include "allan/noise_terms.hpp"
#include "allan/statistics.hpp"
#include "allan/stream.hpp"

#include <cstddef>
#include <memory>
#include <vector>

namespace gyrf::core {

// Averaging-factor sets; values pinned to gyrf_allan_taus'.
enum class AllanTaus { octave = 0, decade = 1, all = 2, per_decade = 3, explicit_list = 4 };

struct AllanSettings {
    AllanStat stat = AllanStat::oadev;
    bool angle_input = false; // false: a rate series, integrated first
    AllanTaus taus = AllanTaus::octave;
    int per_decade = 10;                 // for AllanTaus::per_decade
    double level = 0.683;                // confidence level of the intervals
    double tau_limit = 0.1;              // generated sets stop at this fraction of the record
    std::vector<std::size_t> explicit_m; // for AllanTaus::explicit_list
};

// Per tau (in the order computed) and the noise terms.
struct AllanResult {
    std::vector<double> af, tau, dev, lo, hi, edf, count, alpha, simple, skipped;
    NoiseFit fit;
    NoiseTerms slopes;
};

class AllanAnalysis {
public:
    AllanSettings settings;

    // Analyses x[0..n-1] sampled at rate_hz (> 0, finite: the caller's
    // check). Throws Error: not_enough_data (n < 3, no factor fits), bad_data
    // (a sample not finite or beyond +-1e150, naming its index). Reuses one
    // work buffer of n + 1 doubles across calls; for a long all-tau OADEV run
    // (about 1e9 terms) up to 3 threads that end before it returns.
    std::unique_ptr<AllanResult> run(const double *x, std::size_t n, double rate_hz);

private:
    AngleSeries angle_; // written in full before it is read: not zeroed on growth
};

// The stream's current octave OADEV as a full result: intervals at `level`,
// the noise type per tau from the local slope of the variance (the stream
// keeps no data to identify it from), and the noise terms. Throws Error
// (not_enough_data) when no tau has a term yet.
std::unique_ptr<AllanResult> analyze_stream(const AllanStream &stream, double level);

} // namespace gyrf::core
