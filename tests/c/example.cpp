// C++17 use of the C API: a small RAII wrapper (the model is destroyed on every path,
// errors become exceptions carrying the library's message), linked against the shared
// library. Runs a pitch oscillation for every available model kind and checks that the
// state-space model's lift lags the quasi-steady one on the way up through stall; then flies
// the aircraft through a Cobra with both strip models (the unsteady strips keep the lift
// longer, so the quasi-steady aircraft pitches further), and rolls a flight back from a
// snapshot.
#include "hialpha.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

void check(HialphaStatus s, const char *what) {
    if (s != HIALPHA_OK) {
        throw std::runtime_error(std::string(what) + ": " + hialpha_status_message(s));
    }
}

class AeroModel {
  public:
    explicit AeroModel(HialphaModelKind kind) {
        HialphaAeroModel *raw = nullptr;
        check(hialpha_aero_create(kind, &raw), "hialpha_aero_create");
        model_.reset(raw);
    }
    void reset(double alpha_deg, double q_deg_s, double airspeed_m_s, double canard_deg) {
        check(hialpha_aero_reset(model_.get(), alpha_deg, q_deg_s, airspeed_m_s, canard_deg),
              "hialpha_aero_reset");
    }
    HialphaAeroOutput step(double dt_s, double alpha_deg, double q_deg_s, double airspeed_m_s,
                           double canard_deg) {
        check(hialpha_aero_step(model_.get(), dt_s, alpha_deg, q_deg_s, airspeed_m_s,
                                canard_deg),
              "hialpha_aero_step");
        HialphaAeroOutput out{};
        check(hialpha_aero_get_output(model_.get(), &out), "hialpha_aero_get_output");
        return out;
    }
    std::vector<unsigned char> snapshot() const {
        std::vector<unsigned char> bytes(hialpha_aero_snapshot_size());
        check(hialpha_aero_get_snapshot(model_.get(), bytes.data(), bytes.size()),
              "hialpha_aero_get_snapshot");
        return bytes;
    }
    void restore(const std::vector<unsigned char> &bytes) {
        check(hialpha_aero_set_snapshot(model_.get(), bytes.data(), bytes.size()),
              "hialpha_aero_set_snapshot");
    }

  private:
    struct Destroy {
        void operator()(HialphaAeroModel *m) const noexcept { (void)hialpha_aero_destroy(m); }
    };
    std::unique_ptr<HialphaAeroModel, Destroy> model_;
};

class Aircraft {
  public:
    explicit Aircraft(HialphaAircraftAeroMode mode) {
        HialphaAircraft *raw = nullptr;
        check(hialpha_aircraft_create(mode, &raw), "hialpha_aircraft_create");
        ac_.reset(raw);
    }
    HialphaAircraftControls trim_level(double airspeed_m_s, double altitude_m) {
        check(hialpha_aircraft_trim_level(ac_.get(), airspeed_m_s, altitude_m, 0.0, 0),
              "hialpha_aircraft_trim_level");
        HialphaAircraftControls c{};
        check(hialpha_aircraft_get_controls(ac_.get(), &c), "hialpha_aircraft_get_controls");
        return c;
    }
    HialphaAircraftOutput step(double dt_s, const HialphaAircraftControls &c) {
        check(hialpha_aircraft_set_controls(ac_.get(), c.elevator_deg, c.aileron_deg,
                                            c.rudder_deg, c.throttle),
              "hialpha_aircraft_set_controls");
        check(hialpha_aircraft_step(ac_.get(), dt_s), "hialpha_aircraft_step");
        HialphaAircraftOutput out{};
        check(hialpha_aircraft_get_output(ac_.get(), &out), "hialpha_aircraft_get_output");
        return out;
    }
    std::vector<unsigned char> snapshot() const {
        std::vector<unsigned char> bytes(hialpha_aircraft_snapshot_size());
        check(hialpha_aircraft_get_snapshot(ac_.get(), bytes.data(), bytes.size()),
              "hialpha_aircraft_get_snapshot");
        return bytes;
    }
    void restore(const std::vector<unsigned char> &bytes) {
        check(hialpha_aircraft_set_snapshot(ac_.get(), bytes.data(), bytes.size()),
              "hialpha_aircraft_set_snapshot");
    }

  private:
    struct Destroy {
        void operator()(HialphaAircraft *a) const noexcept { (void)hialpha_aircraft_destroy(a); }
    };
    std::unique_ptr<HialphaAircraft, Destroy> ac_;
};

// Peak alpha of a Cobra (full aft stick for 2 s from level flight at 140 m/s, 1000 m).
double cobra_peak_alpha_deg(HialphaAircraftAeroMode mode) {
    Aircraft ac(mode);
    HialphaAircraftControls trim = ac.trim_level(140.0, 1000.0), c = trim;
    double peak = -180.0;
    for (int k = 1; k <= 800; ++k) {
        c.elevator_deg = (k > 200 && k <= 600) ? -35.0 : trim.elevator_deg;
        peak = std::fmax(peak, ac.step(0.005, c).alpha_deg);
    }
    return peak;
}

bool available(HialphaModelKind kind) {
    HialphaAeroModel *m = nullptr;
    HialphaStatus s = hialpha_aero_create(kind, &m);
    if (s == HIALPHA_OK) check(hialpha_aero_destroy(m), "hialpha_aero_destroy");
    return s == HIALPHA_OK;
}

// Lift at alpha = 34 deg on the way up of a 20 +- 15 deg, 1 Hz oscillation.
double cl_on_upstroke(HialphaModelKind kind) {
    AeroModel m(kind);
    const double pi = 3.141592653589793, dt = 0.001;
    m.reset(20.0, 0.0, 20.0, 0.0);
    double cl_up = NAN;
    for (int k = 1; k <= 2000; ++k) {
        double t = k * dt;
        double alpha = 20.0 + 15.0 * std::sin(2 * pi * t);
        double q = 15.0 * 2 * pi * std::cos(2 * pi * t);
        HialphaAeroOutput o = m.step(dt, alpha, q, 20.0, 0.0);
        if (k > 1000 && q > 0 && alpha >= 34.0 && std::isnan(cl_up)) cl_up = o.cl;
    }
    return cl_up;
}

}  // namespace

int main() {
    try {
        std::printf("hialpha %s from C++17\n", hialpha_version());
        int ran = 0;
        for (HialphaModelKind kind = 0; kind < HIALPHA_MODEL_KIND_COUNT; ++kind) {
            if (!available(kind)) continue;
            AeroModel m(kind);
            m.reset(5.0, 0.0, 25.0, 0.0);
            auto first = m.step(0.01, 6.0, 100.0, 25.0, 1.0);
            auto snap = m.snapshot();
            auto a = m.step(0.01, 7.0, 100.0, 25.0, 1.0);
            m.restore(snap);
            auto b = m.step(0.01, 7.0, 100.0, 25.0, 1.0);
            if (a.cl != b.cl || a.cm != b.cm) throw std::runtime_error("snapshot replay differs");
            std::printf("  %-12s cl %.6f -> %.6f\n", hialpha_model_kind_name(kind), first.cl, a.cl);
            ++ran;
        }
        // Dynamic stall: the separation lag keeps the flow attached longer on the upstroke.
        double qs = cl_on_upstroke(HIALPHA_MODEL_QUASI_STEADY);
        double ss = cl_on_upstroke(HIALPHA_MODEL_STATE_SPACE);
        std::printf("  cl at 34 deg upstroke: quasi-steady %.4f, state-space %.4f\n", qs, ss);
        if (!(ss > qs)) throw std::runtime_error("state-space lift does not exceed quasi-steady");
        // The aircraft: a Cobra with both strip models, and a roll-back.
        double peak_qs = cobra_peak_alpha_deg(HIALPHA_AIRCRAFT_AERO_QUASI_STEADY);
        double peak_us = cobra_peak_alpha_deg(HIALPHA_AIRCRAFT_AERO_UNSTEADY);
        std::printf("  Cobra peak alpha: quasi-steady %.1f deg, unsteady %.1f deg\n", peak_qs,
                    peak_us);
        if (!(peak_us > 70.0 && peak_qs > peak_us)) {
            throw std::runtime_error("the Cobra does not reach 70 deg or the models agree");
        }
        {
            Aircraft ac(HIALPHA_AIRCRAFT_AERO_UNSTEADY);
            HialphaAircraftControls c = ac.trim_level(160.0, 2000.0);
            c.aileron_deg = 10.0;
            ac.step(0.005, c);
            auto snap = ac.snapshot();
            auto a = ac.step(0.005, c);
            ac.restore(snap);
            auto b = ac.step(0.005, c);
            if (a.phi_deg != b.phi_deg || a.p_deg_s != b.p_deg_s) {
                throw std::runtime_error("aircraft snapshot replay differs");
            }
        }
        // Errors arrive as exceptions with the library's message.
        try {
            AeroModel bad(HIALPHA_MODEL_KIND_COUNT);
            throw std::logic_error("an invalid kind was accepted");
        } catch (const std::runtime_error &e) {
            std::printf("  expected error: %s\n", e.what());
        }
        try {
            Aircraft slow(HIALPHA_AIRCRAFT_AERO_UNSTEADY);
            slow.trim_level(20.0, 1000.0);
            throw std::logic_error("a trim at 20 m/s was accepted");
        } catch (const std::runtime_error &e) {
            std::printf("  expected error: %s\n", e.what());
        }
        std::printf("example: ok, %d model kinds\n", ran);
        return ran >= 2 ? 0 : 1;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "example failed: %s\n", e.what());
        return 1;
    }
}
