#pragma once
/// Sensors sampled during a run: pressure probes, water-level gauges, the surge front and fluid speed
/// statistics. Each one is a value type; `measure` turns the particle state into one number in SI units.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_set.hpp"

namespace mps {

/// Mean pressure [Pa] of the fluid, wall and body particles in a disc (ball) or a box. A probe with no such
/// particle in its region is dry and reads 0; free-surface particles in the region count with their pressure
/// of 0.
template <int Dim>
struct PressureProbe {
  bool is_box = false;
  Vec<Dim> center = Vec<Dim>::Zero();                           ///< disc centre [m]
  Real radius = 0;                                              ///< disc radius [m]
  Vec<Dim> lower = Vec<Dim>::Zero(), upper = Vec<Dim>::Zero();  ///< box corners [m]

  bool contains(const Vec<Dim>& x) const {
    if (!is_box) return (x - center).squaredNorm() <= radius * radius;
    return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
  }
};

/// Free-surface elevation [m] at a horizontal position: in the column of fluid particles within `half_width`
/// of it, the top of the stack that rises from the lowest particle without a vertical gap above `max_gap`
/// (splashes above the gap are ignored), plus l0 / 2, minus `datum`. NaN when the column holds no fluid.
template <int Dim>
struct WaterLevelGauge {
  Vec<Dim> position = Vec<Dim>::Zero();  ///< horizontal position; the vertical (last) component is not used
  Real half_width = 0;                   ///< [m]
  Real max_gap = 0;                      ///< [m]
  Real datum = 0;                        ///< elevation reported as 0 [m]
};

/// Leading edge of the fluid along a direction: max over fluid particles of (x_i - origin) . direction + l0 /
/// 2 [m].
template <int Dim>
struct FrontSensor {
  Vec<Dim> origin = Vec<Dim>::Zero();
  Vec<Dim> direction = Vec<Dim>::UnitX();  ///< unit vector
};

/// Root-mean-square or maximum speed of the fluid particles [m/s].
struct FluidSpeedSensor {
  bool maximum = false;
};

template <int Dim>
struct Sensor {
  std::string name;
  std::variant<PressureProbe<Dim>, WaterLevelGauge<Dim>, FrontSensor<Dim>, FluidSpeedSensor> kind;
};

namespace detail {
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;
/// A sum and a count, added together in one `ordered_sum` pass.
struct SumCount {
  Real sum = 0;
  Index count = 0;
  SumCount& operator+=(const SumCount& o) {
    sum += o.sum;
    count += o.count;
    return *this;
  }
};
}  // namespace detail

/// The reading of one sensor for the active particles of `p`; `l0` is the particle spacing [m].
template <int Dim>
Real measure(const Sensor<Dim>& sensor, const ParticleSet<Dim>& p, Real l0) {
  const Index n = p.n_active();
  return std::visit(
      detail::Overloaded{
          [&](const PressureProbe<Dim>& probe) -> Real {
            const auto s = ordered_sum<detail::SumCount>(n, [&](Index i) {
              return carries_pressure(p.kind[i]) && probe.contains(p.position[i])
                         ? detail::SumCount{p.pressure[i], 1}
                         : detail::SumCount{};
            });
            return s.count > 0 ? s.sum / s.count : 0;
          },
          [&](const WaterLevelGauge<Dim>& gauge) -> Real {
            std::vector<Real> heights;
            for (Index i = 0; i < n; ++i) {
              if (p.kind[i] != ParticleKind::fluid) continue;
              Real d2 = 0;
              for (int d = 0; d < Dim - 1; ++d) d2 += std::pow(p.position[i][d] - gauge.position[d], 2);
              if (d2 <= gauge.half_width * gauge.half_width) heights.push_back(p.position[i][Dim - 1]);
            }
            if (heights.empty()) return std::numeric_limits<Real>::quiet_NaN();
            std::sort(heights.begin(), heights.end());
            Real top = heights.front();
            for (std::size_t k = 1; k < heights.size() && heights[k] - top <= gauge.max_gap; ++k)
              top = heights[k];
            return top + l0 / 2 - gauge.datum;
          },
          [&](const FrontSensor<Dim>& front) -> Real {
            const Real lead = parallel_max<Real>(n, std::numeric_limits<Real>::lowest(), [&](Index i) {
              return p.kind[i] == ParticleKind::fluid ? (p.position[i] - front.origin).dot(front.direction)
                                                      : std::numeric_limits<Real>::lowest();
            });
            return lead + l0 / 2;
          },
          [&](const FluidSpeedSensor& speed) -> Real {
            if (speed.maximum)
              return std::sqrt(parallel_max<Real>(n, Real(0), [&](Index i) {
                return p.kind[i] == ParticleKind::fluid ? p.velocity[i].squaredNorm() : Real(0);
              }));
            const auto s = ordered_sum<detail::SumCount>(n, [&](Index i) {
              return p.kind[i] == ParticleKind::fluid ? detail::SumCount{p.velocity[i].squaredNorm(), 1}
                                                      : detail::SumCount{};
            });
            return s.count > 0 ? std::sqrt(s.sum / s.count) : 0;
          },
      },
      sensor.kind);
}

}  // namespace mps
