#include "imu_characterisation.hpp"

#include "common.hpp"

namespace gyrf_tool {

ImuCharacterisation::ImuCharacterisation(const Settings &settings, const Recording &rec, double rate,
                                         double sensor_rate, const std::string &file, const std::string &topic)
    : file_(file)
{
    if (gyrf_imu_create(&h_) != GYRF_OK)
        throw CommandError{1, "out of memory"};
    auto set = [&](gyrf_imu_param key, double v) {
        if (gyrf_imu_set_param(h_, key, v) != GYRF_OK)
            throw CommandError{2, gyrf_imu_last_error(h_)};
    };
    set(GYRF_IMU_PARAM_CHOICE, settings.choice);
    set(GYRF_IMU_PARAM_INFLATE, settings.inflate);
    set(GYRF_IMU_PARAM_SEED, static_cast<double>(settings.seed));
    set(GYRF_IMU_PARAM_CLOSED_LOOP, settings.closed_loop ? 1.0 : 0.0);
    // The flight controller's filter step as the recording's own log has it
    // (a PX4 ULog's EKF2_PREDICT_US, an ArduPilot log's SCHED_LOOP_RATE):
    // the EKF parameter files convert at it.
    int from_log = 0;
    int format = GYRF_BAG_NONE;
    const bool log = gyrf_bag_probe(file.c_str(), &format) == GYRF_OK && format >= 0;
    auto logged = [&](const char *name, double lo, double hi, double &value) {
        int found = 0;
        return log && gyrf_log_parameter(file.c_str(), name, &value, &found) == GYRF_OK && found && value >= lo &&
               value <= hi;
    };
    double value = 0.0;
    if (logged("EKF2_PREDICT_US", 1000.0, 20000.0, value)) {
        set(GYRF_IMU_PARAM_PX4_PREDICT_US, value);
        from_log |= 1;
    }
    if (logged("SCHED_LOOP_RATE", 50.0, 2000.0, value)) {
        set(GYRF_IMU_PARAM_ARDUPILOT_LOOP_HZ, value);
        from_log |= 2;
    }
    set(GYRF_IMU_PARAM_FROM_LOG, from_log);
    gyrf_imu_record r{};
    r.struct_size = sizeof r;
    r.file = file.c_str();
    r.topic = topic.c_str();
    r.rate_hz = rate;
    r.rate_from_stamps = rec.time_rate_hz ? 1 : 0;
    r.sensor_rate_hz = sensor_rate > 0.0 ? sensor_rate : 0.0;
    r.stamps = rec.stamp_quality.struct_size ? &rec.stamp_quality : nullptr;
    r.stamps_back = rec.stamps_back;
    r.stamps_repeated = rec.stamps_repeated;
    const gyrf_status st = gyrf_imu_set_record(h_, &r);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file + ": " + status_message(st, gyrf_imu_last_error(h_))};
}

ImuCharacterisation::~ImuCharacterisation() { gyrf_imu_destroy(h_); }

void ImuCharacterisation::add(const Series &s, const std::string &unit)
{
    const gyrf_imu_unit u = unit == "deg/s" ? GYRF_IMU_DEG_S : unit == "rad/s" ? GYRF_IMU_RAD_S : GYRF_IMU_M_S2;
    const gyrf_status st = gyrf_imu_add_axis(h_, s.column.c_str(), u, s.values.data(), s.values.size());
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file_ + ": " + s.column + ": " +
                                                   status_message(st, with_source_line(gyrf_imu_last_error(h_), "sample ", s))};
}

std::vector<AxisView> ImuCharacterisation::axes() const
{
    size_t n = 0;
    gyrf_imu_axis_count(h_, &n);
    std::vector<AxisView> out(n);
    for (size_t i = 0; i < n; ++i) {
        AxisView &v = out[i];
        v.a.struct_size = sizeof v.a;
        gyrf_imu_get_axis(h_, i, &v.a);
        auto array = [&](gyrf_imu_array key) {
            size_t count = 0;
            gyrf_imu_axis_array(h_, i, key, nullptr, 0, &count);
            std::vector<double> x(count);
            gyrf_imu_axis_array(h_, i, key, x.data(), x.size(), &count);
            return x;
        };
        v.tau = array(GYRF_IMU_TAU);
        v.dev = array(GYRF_IMU_DEV);
        v.lo = array(GYRF_IMU_CI_LOW);
        v.hi = array(GYRF_IMU_CI_HIGH);
        v.edf = array(GYRF_IMU_EDF);
        v.model = array(GYRF_IMU_MODEL_DEV);
        v.simulated = array(GYRF_IMU_SIMULATED_DEV);
    }
    return out;
}

gyrf_imu_value ImuCharacterisation::chosen(gyrf_imu_sensor sensor, gyrf_imu_term term, gyrf_imu_choice choice) const
{
    gyrf_imu_value v{};
    v.struct_size = sizeof v;
    gyrf_imu_chosen(h_, sensor, term, choice, &v);
    return v;
}

std::vector<std::string> ImuCharacterisation::warnings() const
{
    size_t length = 0;
    gyrf_imu_warnings(h_, nullptr, 0, &length);
    std::string text(length + 1, '\0');
    gyrf_imu_warnings(h_, text.data(), text.size(), &length);
    text.resize(length);
    std::vector<std::string> out;
    for (std::size_t at = 0; at < text.size();) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        out.push_back(text.substr(at, end - at));
        at = end + 1;
    }
    return out;
}

std::string ImuCharacterisation::report(const std::string &title) const
{
    size_t length = 0;
    gyrf_status st = gyrf_imu_report(h_, title.c_str(), nullptr, 0, &length);
    std::string text(length + 1, '\0');
    if (st == GYRF_OK)
        st = gyrf_imu_report(h_, title.c_str(), text.data(), text.size(), &length);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file_ + ": report: " + status_message(st, gyrf_imu_last_error(h_))};
    text.resize(length);
    return text;
}

std::string ImuCharacterisation::write(const char *name) const
{
    size_t length = 0;
    gyrf_status st = gyrf_imu_write(h_, name, nullptr, 0, &length);
    std::string text(length + 1, '\0');
    if (st == GYRF_OK)
        st = gyrf_imu_write(h_, name, text.data(), text.size(), &length);
    if (st != GYRF_OK)
        throw CommandError{exit_status_of(st), file_ + ": " + name + ": " + status_message(st, gyrf_imu_last_error(h_))};
    text.resize(length);
    return text;
}

std::string axis_unit(const Series &series, const std::string &units_option)
{
    const bool units_given = !units_option.empty() && units_option != "none";
    return series.unit == "m/s^2" ? series.unit : units_given || series.unit.empty() ? units_option : series.unit;
}

} // namespace gyrf_tool
