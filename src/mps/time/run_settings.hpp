#pragma once
/// Settings of a whole run: the step, the time control, the settling phase, the domain and the sensors.
#include <limits>
#include <vector>

#include "mps/bodies/rigid_body.hpp"
#include "mps/boundary/wall.hpp"

#include "mps/sensors/sensors.hpp"
#include "mps/time/step_settings.hpp"

namespace mps {

struct TimeSettings {
  Real dt = 1e-4;                  ///< [s]
  Real end = 1;                    ///< simulated time at which the run stops [s]
  Real output_interval = 0.05;     ///< between particle snapshots [s]; 0 writes only the first and the last
  Real sensor_interval = 0;        ///< between sensor samples [s]; 0 samples every step
  std::vector<Real> output_times;  ///< extra snapshots at these times [s] (the step nearest each), increasing
  /// between checkpoints, in simulated time [s]; 0: none on simulated time
  Real checkpoint_interval = 0;
  /// between checkpoints, in wall-clock time [s] (whichever interval comes first); 0: none on wall time
  double checkpoint_wall_interval = 600;
};

/// How the still fluid is brought to rest at the start of a run (the lattice is not in equilibrium under
/// gravity).
enum class SettlingMethod {
  none,
  gravity_ramp,  ///< g grows as (1 - cos(pi t / T)) / 2 over the settling duration T
  damping,       ///< fluid velocities decay as exp(-t / tau) during the settling duration
};

struct SettlingSettings {
  SettlingMethod method = SettlingMethod::none;
  Real duration = 0;         ///< T [s]
  Real relaxation_time = 0;  ///< tau of the damping method [s]
};

/// The box outside which particles are lost, and the limits a run is held to: it stops when more than a
/// fraction of the fluid is lost or when a fluid particle exceeds `max_speed`, and warns once when one
/// exceeds `speed_bound`.
template <int Dim>
struct DomainSettings {
  Vec<Dim> lower = Vec<Dim>::Zero(), upper = Vec<Dim>::Zero();  ///< [m]
  Real max_lost_fraction = 0.01;                                ///< of the fluid particles [-]
  Real speed_bound = std::numeric_limits<Real>::infinity();     ///< warning threshold [m/s]
  Real max_speed = std::numeric_limits<Real>::infinity();       ///< failure threshold [m/s]
};

template <int Dim>
struct RunSettings {
  StepSettings<Dim> step;
  TimeSettings time;
  SettlingSettings settling;
  DomainSettings<Dim> domain;
  std::vector<Wall<Dim>> walls;        ///< the walls' surfaces, for the checks of the run
  std::vector<RigidBody<Dim>> bodies;  ///< the floating bodies
  std::vector<Sensor<Dim>> sensors;
  /// Run each step on all threads or on one, whichever the governor finds faster (core/thread_governor.hpp);
  /// off, every step uses all threads
  bool adaptive_threads = false;
};

/// The forcing of the settling phase at time t.
inline StepForcing settling_forcing(const SettlingSettings& s, Real t, Real dt) {
  StepForcing f;
  f.time = t;
  if (t >= s.duration || s.method == SettlingMethod::none) return f;
  constexpr Real pi = 3.14159265358979323846;
  if (s.method == SettlingMethod::gravity_ramp) f.gravity_factor = 0.5 * (1 - std::cos(pi * t / s.duration));
  if (s.method == SettlingMethod::damping) f.damping = 1 - std::exp(-dt / s.relaxation_time);
  return f;
}

}  // namespace mps
