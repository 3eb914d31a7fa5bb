// Engine-core benchmark: real-time factor (simulated s per wall s, one core) and the accuracy reached for
//   (a) the ORACLES.md 1000 m cable, 100 links, 6 kn, 1200 s, released from a straight 30 deg start
//       (accuracy: the final top tension against the oracle);
//   (b) the Aurora tow behind the prescribed tow point, 250 m scope, 50 links, through one 250 m diameter
//       turn (300 s), and (c) the same with the DOLPHIN Mk 2 tow vehicle (the coupled default); accuracy
//       against a run at h = 0.005 s;
// plus the peak resident memory of the process. Prints figures; asserts nothing.
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "bench_support.hpp"
#include "towsim/git_commit.hpp"

using namespace towsim;
using towsim::bench::best_of;
using towsim::bench::col;
using towsim::bench::load;
using towsim::bench::speed_figure;

int main() {
  std::printf("towsim %s (%s) engine-core benchmark, one core\n", TOWSIM_VERSION, TOWSIM_GIT_COMMIT);

  // (a) oracle cable: RK4 at its stability limit, and ROS2 with the implicit drag (frozen 4 steps).
  struct Method {
    const char* integrator;
    const char* step;
    const char* refresh;
  };
  for (const Method& me : {Method{"rk4", "0.05", "1"}, Method{"ros2", "0.1", "1"}, Method{"ros2", "0.1", "8"}}) {
    const bool ros2 = std::string(me.integrator) == "ros2";  // the only one with a Jacobian refresh
    const Model m = load("oracles/steady_tow_1000m.yaml",
                         {"initial.shape=straight", "initial.angle_deg=30", std::string("simulation.integrator=") + me.integrator,
                          std::string("simulation.step_s=") + me.step,
                          std::string("simulation.jacobian_refresh_steps=") + (ros2 ? me.refresh : "null"), "output.rate_hz=1"});
    const RunResult r = best_of(m, 5);
    const double top = col(r, "tension_top").back();
    std::printf("(a) 1000 m / 100 links / 6 kn / 1200 s, %s h = %s s (refresh %s): %s, %s (%.3f s wall, "
                "%ld evals), top tension %.2f N vs oracle 12113.22 N (%+.4f %%), depth %.2f m vs 329.44 m\n",
                me.integrator, me.step, me.refresh, r.status.str().c_str(), speed_figure(r, m).c_str(),
                r.wall_seconds, r.evaluations, top, 100.0 * (top - 12113.22) / 12113.22, col(r, "depth").back());
  }

  // (b) Aurora turn behind the prescribed tow point, and (c) the coupled default (DOLPHIN Mk 2 + the same
  // cable and towfish, turn flown by the vehicle's guidance): the same maneuver, so the ratio of their wall
  // times is the cost of the free vehicle.
  for (const char* cfg : {"prescribed.yaml", "default.yaml"}) {
    const char* tag = std::string(cfg) == "prescribed.yaml" ? "(b) prescribed" : "(c) coupled RMV";
    const Model ref_m = load(cfg, {"simulation.integrator=rk4", "simulation.step_s=0.005"});
    const RunResult ref = run_simulation(ref_m, initial_state(ref_m));
    for (const char* step : {"0.05", "0.1"}) {
      const Model m = load(cfg, {"simulation.integrator=rk4", std::string("simulation.step_s=") + step});
      const RunResult r = best_of(m, 5);
      double dT = 0.0, dz = 0.0, dphi = 0.0;
      for (std::size_t i = 0; i < std::min(r.history.samples(), ref.history.samples()); ++i) {
        dT = std::max(dT, std::abs(col(r, "tension_top")[i] - col(ref, "tension_top")[i]));
        dz = std::max(dz, std::abs(col(r, "depth")[i] - col(ref, "depth")[i]));
        dphi = std::max(dphi, std::abs(col(r, "roll")[i] - col(ref, "roll")[i]));
      }
      std::printf("%s Aurora 250 m / 50 links / 250 m turn / 300 s, RK4 h = %s s: %s, %s (%.3f s wall), "
                  "max deviation from h = 0.005 s: tension %.3f N, depth %.2e m, roll %.2e rad\n",
                  tag, step, r.status.str().c_str(), speed_figure(r, m).c_str(), r.wall_seconds, dT, dz, dphi);
    }
  }

  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak resident memory of this process: %.1f MB\n", ru.ru_maxrss / 1024.0);
  return 0;
}
