// The C API from C++17: an RAII handle, exceptions for statuses, std::vector columns
// for a climb profile, and one handle shared by several threads.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "psmodel.h"

namespace {

struct AircraftDeleter {
    void operator()(PsmAircraft *a) const noexcept { psm_aircraft_free(a); }
};
using Aircraft = std::unique_ptr<PsmAircraft, AircraftDeleter>;

// Throws with the library's message when a call fails.
void check(PsmStatus status, const char *what) {
    if (status != PSM_OK) {
        throw std::runtime_error(std::string(what) + ": " + psm_status_string(status) + ": " +
                                 psm_last_error_message());
    }
}

Aircraft make_aircraft(const char *code) {
    PsmAircraft *raw = nullptr;
    check(psm_aircraft_new(code, &raw), "psm_aircraft_new");
    return Aircraft(raw);
}

int failures = 0;

void expect(bool ok, const std::string &what) {
    if (!ok) {
        std::fprintf(stderr, "check failed: %s\n", what.c_str());
        ++failures;
    }
}

}  // namespace

int main() {
    try {
        Aircraft a321 = make_aircraft("A321");
        const PsmOptions options = psm_options_default();

        // A climb from FL50 to FL290 at 250 kt CAS below FL100 and 290 kt above, the rate of
        // climb falling from 12 m/s to 5 m/s.
        const std::size_t n = 61;
        std::vector<double> mass(n, 85000.0), fl(n), cas(n), roc(n);
        for (std::size_t i = 0; i < n; ++i) {
            fl[i] = 50.0 + 4.0 * static_cast<double>(i);
            cas[i] = (fl[i] < 100.0 ? 250.0 : 290.0) * 1852.0 / 3600.0;
            roc[i] = 12.0 - 7.0 * static_cast<double>(i) / static_cast<double>(n - 1);
        }
        std::vector<double> fuel(n), mach(n), thrust(n);
        std::vector<std::uint32_t> status(n), limits(n);
        PsmBatchInput in{};
        in.mass_kg = mass.data();
        in.flight_level = fl.data();
        in.calibrated_airspeed_m_s = cas.data();
        in.rate_of_climb_m_s = roc.data();
        PsmBatchOutput out{};
        out.status = status.data();
        out.limit_flags = limits.data();
        out.fuel_flow_kg_s = fuel.data();
        out.mach = mach.data();
        out.thrust_n = thrust.data();
        check(psm_batch_evaluate(a321.get(), &options, n, &in, &out), "psm_batch_evaluate");

        for (std::size_t i = 0; i < n; ++i) {
            expect(status[i] == PSM_OK, "row " + std::to_string(i) + " status");
            // Climbing needs more thrust than drag alone: T > m g sin(theta).
            expect(thrust[i] > 85000.0 * 9.80665 * roc[i] / (mach[i] * 340.0),
                   "climb thrust at row " + std::to_string(i));
            // Constant CAS gives a rising Mach number with altitude.
            if (i > 0 && (fl[i] < 100.0) == (fl[i - 1] < 100.0)) {
                expect(mach[i] > mach[i - 1], "Mach rises at constant CAS, row " +
                                                  std::to_string(i));
            }
        }
        // An A321 in climb burns 0.8-3.5 kg/s.
        expect(fuel.front() > 0.8 && fuel.front() < 3.5, "fuel flow at FL50");
        std::printf("A321 climb: fuel flow %.3f kg/s at FL%.0f (M%.3f), %.3f kg/s at FL%.0f "
                    "(M%.3f)\n",
                    fuel.front(), fl.front(), mach.front(), fuel.back(), fl.back(), mach.back());

        // The same handle from four threads at once: the same numbers as the batch.
        std::vector<std::thread> threads;
        std::vector<int> thread_ok(4, 1);
        for (int t = 0; t < 4; ++t) {
            threads.emplace_back([&, t] {
                for (std::size_t i = static_cast<std::size_t>(t); i < n; i += 4) {
                    PsmFlightState s = psm_flight_state_steady(mass[i], 0.0, fl[i]);
                    s.speed_kind = PSM_SPEED_KIND_CALIBRATED_AIRSPEED;
                    s.calibrated_airspeed_m_s = cas[i];
                    s.rate_of_climb_m_s = roc[i];
                    PsmPointResult r{};
                    if (psm_point_evaluate(a321.get(), &s, &options, &r) != PSM_OK ||
                        r.fuel_flow_kg_s != fuel[i]) {
                        thread_ok[static_cast<std::size_t>(t)] = 0;
                    }
                }
            });
        }
        for (auto &th : threads) {
            th.join();
        }
        for (int t = 0; t < 4; ++t) {
            expect(thread_ok[static_cast<std::size_t>(t)] == 1,
                   "thread " + std::to_string(t) + " got the batch's numbers");
        }

        // A status becomes an exception with the library's message.
        bool thrown = false;
        try {
            make_aircraft("NOPE");
        } catch (const std::runtime_error &e) {
            thrown = std::string(e.what()).find("unknown aircraft type 'NOPE'") !=
                     std::string::npos;
        }
        expect(thrown, "unknown aircraft throws with the message");
    } catch (const std::exception &e) {
        std::fprintf(stderr, "unexpected: %s\n", e.what());
        return 1;
    }
    if (failures == 0) {
        std::printf("cpp_example: all checks passed\n");
    }
    return failures == 0 ? 0 : 1;
}
