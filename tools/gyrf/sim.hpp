// Pieces shared by the simulating and filtering subcommands (simulate,
// filter, mc, paper, demo): a reproducible Gaussian source, AR simulation, and
// an RAII estimator over the C API.
#pragma once

#include "choices.hpp"
#include "common.hpp"

#include <gyrf/gyrf.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace gyrf_tool {

// The library's reproducible Gaussian stream (gyrf_normals): the same seed
// gives the same series on every platform.
class Noise {
public:
    explicit Noise(std::uint64_t seed) : s_(seed) {}
    double gauss()
    {
        double x = 0.0;
        gyrf_normals(&s_, &x, 1);
        return x;
    }

private:
    std::uint64_t s_;
};

inline std::vector<double> parse_list(const std::string &text, const char *option)
{
    std::vector<double> v;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        char *end = nullptr;
        const double x = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !std::isfinite(x))
            throw CommandError{2, std::string(option) + ": not a number: \"" + item + "\""};
        v.push_back(x);
    }
    if (v.empty())
        throw CommandError{2, std::string(option) + ": empty list"};
    return v;
}

struct Model {
    std::vector<double> a;
    double q = 1.0, r = 1.0;
};

// Truth z and measurement y of the AR model plus white noise; a burn-in of
// 2000 steps brings a stationary model to its stationary distribution.
inline void simulate(const Model &m, std::size_t n, std::uint64_t seed, std::vector<double> &z, std::vector<double> &y)
{
    Noise noise(seed);
    const std::size_t p = m.a.size();
    std::vector<double> hist(p, 0.0);
    const double sw = std::sqrt(m.q), sv = std::sqrt(m.r);
    z.resize(n);
    y.resize(n);
    for (std::size_t k = 0; k < n + 2000; ++k) {
        double zn = sw * noise.gauss();
        for (std::size_t i = 0; i < p; ++i)
            zn += m.a[i] * hist[i];
        for (std::size_t i = p - 1; i >= 1; --i)
            hist[i] = hist[i - 1];
        hist[0] = zn;
        if (k >= 2000) {
            z[k - 2000] = zn;
            y[k - 2000] = zn + sv * noise.gauss();
        }
    }
}

inline gyrf_method method_of(const std::string &name)
{
    gyrf_method m;
    if (gyrf_method_from_name(name.c_str(), &m) != GYRF_OK)
        throw CommandError{2, "unknown method \"" + name + "\" (" + choice_list(family_names(gyrf_method_name), "") +
                                  ")"};
    return m;
}

// One line on stderr for a particle filter's degeneracy counters, a warning
// when the cloud collapsed (its std was floored). Nothing for KF/UKF.
void report_collapse(const std::string &label, gyrf_method method, const gyrf_state &s);

// The model and rate as the estimator and the simulator need them, each
// fault named by its option (gyrf_create reports only a status).
inline void check_model(const Model &m, double rate, bool particle_method = false)
{
    if (m.a.empty() || m.a.size() > 64)
        throw CommandError{2, "--ar: 1 to 64 coefficients"};
    if (!std::isfinite(m.q) || !(m.q > 0.0))
        throw CommandError{2, "--q must be a finite number > 0"};
    if (!std::isfinite(m.r) || m.r < 0.0 || (particle_method && !(m.r > 0.0)))
        throw CommandError{2, particle_method ? "--r must be a finite number > 0 for a particle filter"
                                              : "--r must be a finite number >= 0"};
    if (!std::isfinite(rate) || !(rate > 0.0))
        throw CommandError{2, "--rate must be a finite number > 0"};
    // The exact filter on one sample checks stationarity (a root on or
    // outside the unit circle is GYRF_E_INVALID_ARG) without a handle.
    const double y0 = 0.0;
    if (gyrf_ar_kalman_filter(m.a.data(), m.a.size(), m.q, m.r > 0 ? m.r : 1.0, &y0, 1, nullptr, nullptr, nullptr) ==
        GYRF_E_INVALID_ARG)
        throw CommandError{2, "--ar: the AR model is not stationary (a root on or outside the unit circle)"};
}

struct Estimator {
    gyrf_estimator *g = nullptr;
    Estimator(gyrf_method method, const Model &m, double rate, std::size_t particles, std::uint64_t seed,
              int resampler, double ess, bool collapse_guard = true)
    {
        check_model(m, rate, is_particle(method));
        const gyrf_status st = gyrf_create(&g, method, 1, m.a.data(), m.a.size(), &m.q, &m.r, rate, 0);
        if (st != GYRF_OK)
            throw CommandError{exit_status_of(st), std::string("cannot create the estimator: ") + gyrf_strerror(st)};
        settings(method, particles, seed, resampler, ess, collapse_guard);
    }
    // The random-walk + Gauss-Markov model of gyrf_model_from_noise (filter --model-from allan).
    Estimator(gyrf_method method, const gyrf_noise_model &m, double rate, std::size_t particles, std::uint64_t seed,
              int resampler, double ess, bool collapse_guard = true)
    {
        const gyrf_status st = gyrf_create_state_space(&g, method, 1, 2, m.F, m.Q, m.P0, &m.var_v, rate);
        if (st != GYRF_OK)
            throw CommandError{exit_status_of(st), std::string("cannot create the estimator: ") + gyrf_strerror(st)};
        settings(method, particles, seed, resampler, ess, collapse_guard);
    }
    void settings(gyrf_method method, std::size_t particles, std::uint64_t seed, int resampler, double ess,
                  bool collapse_guard)
    {
        // A setting refused: the handle goes with the exception (the
        // destructor does not run for a constructor that throws).
        try {
            if (is_particle(method)) {
                set(GYRF_PARAM_PARTICLES, static_cast<double>(particles));
                // Seeds derived per run (mc) wrap into the C API's 0..2^53.
                set(GYRF_PARAM_SEED, static_cast<double>(seed % 9007199254740993ull));
                set(GYRF_PARAM_RESAMPLER, resampler);
                set(GYRF_PARAM_ESS_THRESHOLD, ess);
                set(GYRF_PARAM_COLLAPSE_GUARD, collapse_guard ? 1.0 : 0.0);
            }
        } catch (...) {
            gyrf_destroy(g);
            g = nullptr;
            throw;
        }
    }
    ~Estimator() { gyrf_destroy(g); }
    Estimator(const Estimator &) = delete;
    Estimator &operator=(const Estimator &) = delete;
    void set(gyrf_param k, double v)
    {
        const gyrf_status st = gyrf_set_param(g, k, v);
        if (st != GYRF_OK)
            throw CommandError{exit_status_of(st), gyrf_last_error(g)};
    }
    // The estimate after each of y's samples (est resized to match); a
    // failure is the library's status and message.
    void push_block(const std::vector<double> &y, std::vector<double> &est)
    {
        est.resize(y.size());
        if (const gyrf_status st = gyrf_push_block(g, y.data(), y.size(), est.data()); st != GYRF_OK)
            throw CommandError{1, status_message(st, gyrf_last_error(g))};
    }
};

// The drift model of a recording, as `gyrf filter` identifies it: exact ML of
// AR(p) + white noise, order by BIC up to 4, on the first max_samples samples
// (0: all; said on stderr unless quiet); var(v) floored at 1e-6 var(w) for
// particle filters (estimate_cmds.cpp).
Model identify_filter_model(const std::string &file, const std::vector<double> &y, double rate, bool particles,
                            bool quiet, std::size_t max_samples);

// The default bound of that stretch: 2^20 samples (2.9 h at 100 Hz), where
// the ML of orders 1..4 takes a few seconds; a drift model identified on
// hours of a static record does not change with more of the same.
constexpr std::size_t kIdentifySamples = std::size_t{1} << 20;

} // namespace gyrf_tool
