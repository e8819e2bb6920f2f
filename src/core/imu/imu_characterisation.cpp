#include "imu/imu_characterisation.hpp"

#include "util/number_text.hpp"
#include "util/error.hpp"

namespace gyrf::core::imu {

namespace {

// "%.4g"-style text of v, "-" when it is not finite (as the messages want).
std::string text_or_dash(double v, int precision)
{
    return std::isfinite(v) ? general(v, precision) : "-";
}

} // namespace

void ImuCharacterisation::add_axis(const std::string &name, AxisUnit unit, const double *x, std::size_t n)
{
    if (!(record.rate_hz > 0.0))
        fail(ErrorKind::state, "no record yet: set the record's rate before adding an axis");
    if (axes() > 0 && n != samples_)
        fail(ErrorKind::invalid_argument, "axis " + name + " has " + std::to_string(n) + " samples, the others " +
                                              std::to_string(samples_) + ": the axes of one recording share their rows");
    AxisCharacterisation a = characterise_axis(x, n, record.rate_hz, unit, name, seed, axes(), closed_loop);
    samples_ = n;
    std::vector<AxisCharacterisation> &into = a.accel ? accel : gyro;
    order_.emplace_back(a.accel, into.size());
    into.push_back(std::move(a));
}

double ImuCharacterisation::hours() const
{
    return static_cast<double>(samples_) / record.rate_hz / 3600.0;
}

const AxisCharacterisation &ImuCharacterisation::axis(std::size_t i) const
{
    const auto &[is_accel, k] = order_.at(i);
    return is_accel ? accel[k] : gyro[k];
}

Chosen ImuCharacterisation::choose(bool accelerometer, bool random_walk, Choice how) const
{
    const std::vector<AxisCharacterisation> &axes = accelerometer ? accel : gyro;
    Estimate AxisCharacterisation::*field = random_walk ? &AxisCharacterisation::K : &AxisCharacterisation::N;
    Chosen c;
    if (axes.empty())
        return c;
    if (how == Choice::worst) {
        const AxisCharacterisation *w = &axes.front();
        for (const AxisCharacterisation &a : axes)
            if ((a.*field).written() > (w->*field).written())
                w = &a;
        c.value = (w->*field).written();
        c.sigma = (w->*field).resolved ? (w->*field).sigma : NAN;
        c.from = w->name;
        c.resolved = (w->*field).resolved;
        return c;
    }
    double sum = 0.0, var = 0.0;
    c.from = "mean of";
    for (const AxisCharacterisation &a : axes) {
        sum += (a.*field).written();
        var += (a.*field).sigma * (a.*field).sigma;
        c.from += " " + a.name;
        c.resolved = c.resolved && (a.*field).resolved;
    }
    const double n = static_cast<double>(axes.size());
    c.value = sum / n;
    c.sigma = c.resolved ? std::sqrt(var) / n : NAN;
    return c;
}

std::vector<std::string> ImuCharacterisation::warnings() const
{
    std::vector<std::string> w;
    const RecordInfo &r = record;
    if (r.stamps && r.stamps->gaps > 0)
        w.push_back("the time stamps show " + std::to_string(r.stamps->gaps) + " gap(s), " +
                    std::to_string(r.stamps->missing) + " sample(s) missing: analysed as evenly spaced");
    if (r.stamps_back > 0 || r.stamps_repeated > 0)
        w.push_back(std::to_string(r.stamps_back) + " stamp(s) went back and " + std::to_string(r.stamps_repeated) +
                    " repeated the previous one");
    // The sensor's rate against the stamps': unfiltered decimation by k keeps
    // the per-sample noise and divides the rate, so the density read from the
    // record is sqrt(k) times the sensor's.
    if (r.sensor_rate_hz > 0.0 && r.rate_from_stamps) {
        const double ratio = r.sensor_rate_hz / r.rate_hz;
        if (std::abs(ratio - 1.0) > 0.01) {
            if (ratio > 1.0) {
                const double k = std::round(ratio);
                const bool integer = k >= 2.0 && std::abs(ratio - k) < 0.02 * k;
                w.push_back("the time stamps show " + text_or_dash(r.rate_hz, 6) + " Hz, not the sensor's " +
                            text_or_dash(r.sensor_rate_hz, 6) + " Hz (--rate)" +
                            (integer ? ": every " + fixed(k, 0) + "th sample kept, the record looks decimated"
                                     : ": samples are missing") +
                            ". Decimation without a low-pass filter aliases the white noise: the noise densities "
                            "here are then sqrt(" + text_or_dash(ratio, 3) + ") = " + text_or_dash(std::sqrt(ratio), 3) +
                            "x the sensor's; analyse the full-rate record, or decimate with a filter");
            } else {
                w.push_back("the time stamps show " + text_or_dash(r.rate_hz, 6) + " Hz, faster than --rate " +
                            text_or_dash(r.sensor_rate_hz, 6) + " Hz: the stamps' rate is used");
            }
        }
    }
    // A closed loop that misses the data by more than a quarter (median) or
    // a factor 2 somewhere: the five-term model does not describe this sensor.
    for (const auto *axes : {&gyro, &accel})
        for (const AxisCharacterisation &a : *axes)
            if (a.loop_points > 0 && (a.loop_median > 0.25 || a.loop_worst > 2.0))
                w.push_back(a.name + ": the closed-loop check is poor (simulated curve " +
                            (std::isfinite(100.0 * a.loop_median) ? fixed(100.0 * a.loop_median, 0) : "-") +
                            " % from the data, median; worst " +
                            (std::isfinite(a.loop_worst) ? fixed(a.loop_worst, 2) : "-") +
                            "x): the noise model does not describe this axis well");
    for (const auto *axes : {&gyro, &accel})
        for (const AxisCharacterisation &a : *axes)
            if (!a.K.resolved)
                w.push_back(a.name + ": the record does not resolve the random walk K; its upper bound is "
                                     "written (a longer record would pin it)");
    return w;
}

} // namespace gyrf::core::imu
