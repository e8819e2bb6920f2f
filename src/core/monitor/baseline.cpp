#include "monitor/baseline.hpp"

#include "util/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace gyrf::core::monitor {

double model_avar(const AxisBaseline &b, double tau)
{
    const double n = b.noise_density, f = b.bias_instability, k = b.random_walk;
    return n * n / tau + kFlickerFloor * f * f + k * k * tau / 3.0;
}

void term_shares(const AxisBaseline &b, double tau, double share[3])
{
    const double n = b.noise_density, f = b.bias_instability, k = b.random_walk;
    const double parts[3] = {n * n / tau, kFlickerFloor * f * f, k * k * tau / 3.0};
    const double total = parts[0] + parts[1] + parts[2];
    for (int i = 0; i < 3; ++i)
        share[i] = total > 0.0 ? parts[i] / total : 0.0;
}

void baseline_avar(const AxisBaseline &b, double tau_asked, bool use_measured, double &avar, double &edf)
{
    double tau = tau_asked;
    const std::vector<double> &t = b.taus;
    // A rate a little off the baseline's (stamps measured on another stretch)
    // still reads the curve's end points.
    if (use_measured && t.size() >= 2 && tau >= t.front() / 1.05 && tau < t.front())
        tau = t.front();
    if (use_measured && t.size() >= 2 && tau <= t.back() * 1.05 && tau > t.back())
        tau = t.back();
    if (use_measured && t.size() >= 2 && tau >= t.front() && tau <= t.back()) {
        std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), tau) - t.begin());
        i = std::min(std::max<std::size_t>(i, 1), t.size() - 1);
        const double w = std::log(tau / t[i - 1]) / std::log(t[i] / t[i - 1]);
        avar = std::exp((1.0 - w) * std::log(b.avar[i - 1]) + w * std::log(b.avar[i]));
        edf = std::min(b.edf[i - 1], b.edf[i]);
        return;
    }
    avar = model_avar(b, tau);
    double share[3];
    term_shares(b, tau, share);
    // The AVAR's relative sd: each term's share times twice its coefficient's.
    const double rel = 2.0 * (share[0] * b.noise_density_rel + share[1] * b.bias_instability_rel +
                              share[2] * b.random_walk_rel);
    edf = rel > 0.0 ? 2.0 / (rel * rel) : 1e9;
}

namespace {

using nlohmann::json;

[[noreturn]] void not_a_baseline(const std::string &what)
{
    fail(ErrorKind::bad_data, "not a gyrf imu parameter file (JSON): " + what);
}

double number(const json &j, const char *key, const std::string &where)
{
    if (!j.contains(key) || !j[key].is_number())
        not_a_baseline(where + "." + key + " is not a number");
    return j[key].get<double>();
}

// A term's value and the relative sd its 68 % interval says (half its width
// over the value); 0 when the file has no interval.
void term(const json &axis, const char *key, const std::string &where, double &value, double &rel, bool &resolved)
{
    if (!axis.contains(key) || !axis[key].is_object())
        not_a_baseline(where + "." + key + " is missing");
    const json &t = axis[key];
    value = t.contains("value") && t["value"].is_number() ? t["value"].get<double>() : 0.0;
    resolved = t.value("resolved", false);
    rel = 0.0;
    if (t.contains("ci68") && t["ci68"].is_array() && t["ci68"].size() == 2 && value > 0.0)
        rel = (t["ci68"][1].get<double>() - t["ci68"][0].get<double>()) / (2.0 * value);
}

} // namespace

std::vector<AxisBaseline> baselines_from_json(const std::string &text, const std::string &sensor, double &rate_hz)
{
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception &e) {
        fail(ErrorKind::bad_data, std::string("not a gyrf imu parameter file: not JSON (") + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("axes") || !j["axes"].is_array())
        not_a_baseline("no \"axes\" array");
    rate_hz = number(j, "rate_hz", "");
    std::vector<AxisBaseline> out;
    for (std::size_t i = 0; i < j["axes"].size(); ++i) {
        const json &a = j["axes"][i];
        const std::string where = "axes[" + std::to_string(i) + "]";
        if (!a.is_object() || !a.contains("axis") || !a["axis"].is_string())
            not_a_baseline(where + ".axis is missing");
        if (!sensor.empty() && a.value("sensor", std::string()) != sensor)
            continue;
        AxisBaseline b;
        b.name = a["axis"].get<std::string>();
        b.accelerometer = a.value("sensor", std::string()) == "accelerometer";
        bool resolved = false;
        term(a, "noise_density", where, b.noise_density, b.noise_density_rel, resolved);
        if (!(b.noise_density > 0.0))
            not_a_baseline(where + ".noise_density.value is not > 0");
        term(a, "bias_instability", where, b.bias_instability, b.bias_instability_rel, resolved);
        if (a["bias_instability"].contains("tau") && a["bias_instability"]["tau"].is_number())
            b.bias_instability_tau = a["bias_instability"]["tau"].get<double>();
        const bool b_resolved = resolved;
        term(a, "random_walk", where, b.random_walk, b.random_walk_rel, resolved);
        if (!resolved)
            b.random_walk = 0.0; // an upper bound is no baseline to test against
        // The file's B is the datasheet reading (the curve's floor / 0.664,
        // which holds the white noise's and the random walk's share there
        // too); the model wants the flicker coefficient alone: the floor's
        // AVAR less the other terms' at its tau. None left, or no floor
        // resolved: B is not tested.
        const double tb = b.bias_instability_tau;
        if (b_resolved && b.bias_instability > 0.0 && tb > 0.0) {
            const double floor = kFlickerFloor * b.bias_instability * b.bias_instability;
            const double flicker = floor - b.noise_density * b.noise_density / tb -
                                   b.random_walk * b.random_walk * tb / 3.0;
            const double reading = b.bias_instability;
            b.bias_instability = flicker > 0.1 * floor ? std::sqrt(flicker / kFlickerFloor) : 0.0;
            // Its relative error grows as the share left shrinks.
            if (b.bias_instability > 0.0)
                b.bias_instability_rel *= (reading * reading) / (b.bias_instability * b.bias_instability);
        } else {
            b.bias_instability = 0.0;
        }
        if (a.contains("allan") && a["allan"].is_object()) {
            const json &c = a["allan"];
            if (c.contains("taus") && c.contains("dev") && c.contains("edf") && c["taus"].is_array() &&
                c["taus"].size() == c["dev"].size() && c["taus"].size() == c["edf"].size()) {
                for (std::size_t k = 0; k < c["taus"].size(); ++k) {
                    const double t = c["taus"][k].get<double>(), d = c["dev"][k].get<double>(),
                                 e = c["edf"][k].get<double>();
                    if (t > 0.0 && d > 0.0 && e > 0.0 && (b.taus.empty() || t > b.taus.back())) {
                        b.taus.push_back(t);
                        b.avar.push_back(d * d);
                        b.edf.push_back(e);
                    }
                }
            }
        }
        out.push_back(std::move(b));
    }
    if (out.empty())
        not_a_baseline(sensor.empty() ? "no axes" : "no " + sensor + " axes");
    return out;
}

} // namespace gyrf::core::monitor
