#include "mps/time/run_monitor.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "mps/core/error.hpp"
#include "mps/core/parallel.hpp"

namespace mps {

namespace {

template <int Dim>
std::string point_text(const Vec<Dim>& x) {
  std::string text = "(";
  for (int d = 0; d < Dim; ++d) text += fmt::format("{}{:.4g}", d > 0 ? ", " : "", x[d]);
  return text + ") m";
}

}  // namespace

template <int Dim>
RunMonitor<Dim>::RunMonitor(const RunSettings<Dim>& settings, const ParticleSet<Dim>& p)
    : settings_(settings), last_position_(p.size(), Vec<Dim>::Zero()), entered_wall_(p.size(), -1) {
  for (Index i = 0; i < p.size(); ++i) last_position_[p.id[i]] = p.position[i];
  checks_.speed_bound = settings.domain.speed_bound;
  checks_.max_speed = settings.domain.max_speed;
}

template <int Dim>
ParticleEvent RunMonitor<Dim>::event(Index step, Real t, const ParticleSet<Dim>& p, Index i) const {
  ParticleEvent e;
  e.step = step;
  e.time = t;
  e.particle = p.id[i];
  for (int d = 0; d < Dim && d < 3; ++d) e.position[d] = p.position[i][d];
  e.speed = p.velocity[i].norm();
  return e;
}

template <int Dim>
std::string RunMonitor<Dim>::surroundings(const ParticleSet<Dim>& p, Index i, bool a_step_earlier) const {
  const Real l0 = settings_.step.spacing;
  // positions now, or at the end of the step before (fluid particles move; the others are held)
  const auto at = [&](Index j) -> const Vec<Dim>& {
    return a_step_earlier && p.kind[j] == ParticleKind::fluid ? last_position_[p.id[j]] : p.position[j];
  };
  const Vec<Dim> x = at(i);
  const Real t = a_step_earlier ? last_time_ : time_;
  std::string text = point_text<Dim>(x);
  // the nearest wall surface (where a moving wall is at that time)
  Real wall_distance = std::numeric_limits<Real>::infinity();
  const Wall<Dim>* wall = nullptr;
  for (const auto& w : settings_.walls) {
    const Real d = distance_to(w, w.at_rest(x, t));
    if (d < wall_distance) wall_distance = d, wall = &w;
  }
  if (wall != nullptr) text += fmt::format(", {:.2g} l0 from wall {}", wall_distance / l0, wall->label());
  // the nearest particle (searched by brute force: this runs only for the events a run reports)
  Real nearest = std::numeric_limits<Real>::infinity();
  Index j_nearest = -1;
  for (Index j = 0; j < p.n_active(); ++j) {
    if (j == i) continue;
    const Real d2 = (at(j) - x).squaredNorm();
    if (d2 < nearest) nearest = d2, j_nearest = j;
  }
  if (j_nearest >= 0)
    text += fmt::format(" and {:.2g} l0 from its nearest particle ({} {})", std::sqrt(nearest) / l0,
                        to_string(p.kind[j_nearest]), p.id[j_nearest]);
  return text;
}

template <int Dim>
std::string RunMonitor<Dim>::where(const ParticleSet<Dim>& p, Index i) const {
  std::string text = surroundings(p, i, false);
  if (p.free_surface[i]) text += "; on the free surface";
  if (const std::int32_t w = entered_wall_[p.id[i]]; w >= 0)
    text += fmt::format("; it had crossed into wall {}", settings_.walls[w].label());
  return text;
}

template <int Dim>
std::string RunMonitor<Dim>::where_from(const ParticleSet<Dim>& p, Index i) const {
  return where(p, i) + "; a step earlier it was at " + surroundings(p, i, true);
}

template <int Dim>
std::string RunMonitor<Dim>::collision_hint() const {
  if (settings_.step.collision.enabled) return "";
  return " Collisions are off (collision.enabled = false): nothing then keeps particles from closing in far "
         "below l0 on each other (two splash particles on the free surface have no pressure) or on a wall, "
         "and "
         "the pressure that builds when they do throws them out at many times their speed "
         "(docs/validation.md, "
         "\"What threw particles out of the dam break\"); turn them on.";
}

template <int Dim>
std::vector<std::string> RunMonitor<Dim>::after_step(Index step, Real t, const ParticleSet<Dim>& p) {
  std::vector<std::string> warnings;
  time_ = t;
  const Index n = p.n_active();
  const auto* kind = p.kind.data();
  // the fastest fluid particle
  using Candidate = std::pair<Real, Index>;
  const Candidate fastest = parallel_max<Candidate>(n, Candidate{-1, -1}, [&](Index i) {
    return kind[i] == ParticleKind::fluid ? Candidate{p.velocity[i].squaredNorm(), i} : Candidate{-1, -1};
  });
  if (fastest.second >= 0) {
    const Index i = fastest.second;
    const Real speed = std::sqrt(fastest.first);
    if (speed > checks_.fastest.speed) checks_.fastest = event(step, t, p, i);
    if (!(speed <= settings_.domain.max_speed))
      throw SimulationError(
          fmt::format("fluid particle {} moves at {:.3g} m/s, faster than domain.max_speed = "
                      "{:.3g} m/s: {}.{}",
                      p.id[i], speed, settings_.domain.max_speed, where_from(p, i), collision_hint()));
    if (speed > settings_.domain.speed_bound && !checks_.over_bound.happened()) {
      checks_.over_bound = event(step, t, p, i);
      checks_.over_bound.where = where_from(p, i);
      warnings.push_back(fmt::format(
          "step {} (t = {:.6g} s): fluid particle {} moves at {:.3g} m/s, faster than the speed bound {:.3g} "
          "m/s "
          "(domain.speed_bound): {}.{}",
          step, t, p.id[i], speed, settings_.domain.speed_bound, checks_.over_bound.where, collision_hint()));
    }
  }
  // crossings of the walls' surfaces since the last step (each path in the wall's rest frame, so that a
  // moving wall that sweeps over a particle counts too), and the positions the next step starts from
  const Real before = last_time_;
  last_time_ = t;
  crossed_.resize(n);
  const auto& walls = settings_.walls;
  const Index events = parallel_sum<Index>(n, [&](Index i) -> Index {
    crossed_[i] = -1;
    if (kind[i] != ParticleKind::fluid) return 0;
    Vec<Dim>& from = last_position_[p.id[i]];
    const Vec<Dim> to = p.position[i];
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const SurfaceCrossing c = crossing(walls[w], walls[w].at_rest(from, before), walls[w].at_rest(to, t));
      if (c == SurfaceCrossing::none) continue;
      crossed_[i] = c == SurfaceCrossing::into_solid ? static_cast<std::int32_t>(w) : -2;
      break;
    }
    from = to;
    return crossed_[i] != -1 ? 1 : 0;
  });
  if (events == 0) return warnings;
  for (Index i = 0; i < n; ++i) {
    if (crossed_[i] == -1) continue;
    if (crossed_[i] == -2) {
      entered_wall_[p.id[i]] = -1;  // back on the fluid side
      continue;
    }
    ++checks_.wall_entries;
    const bool first = !checks_.first_wall_entry.happened();
    if (first) {
      checks_.first_wall_entry = event(step, t, p, i);
      checks_.first_wall_entry.where = where(p, i);  // before the particle is marked as inside
    }
    entered_wall_[p.id[i]] = crossed_[i];
    if (!first) continue;
    warnings.push_back(fmt::format(
        "step {} (t = {:.6g} s): fluid particle {} crossed the surface of wall {} into the solid at {:.3g} "
        "m/s: "
        "{}. Particles inside a wall get its pressure and are thrown out; summary.json counts every such "
        "crossing (checks.wall_entries).{}",
        step, t, p.id[i], walls[crossed_[i]].label(), checks_.first_wall_entry.speed,
        checks_.first_wall_entry.where, collision_hint()));
  }
  return warnings;
}

template <int Dim>
Index RunMonitor<Dim>::before_loss(Index step, Real t, const ParticleSet<Dim>& p,
                                   const std::function<bool(Index)>& leaving) {
  const Index n = p.n_active();
  if (parallel_sum<Index>(n, [&](Index i) { return leaving(i) ? Index(1) : Index(0); }) == 0) return 0;
  Index count = 0;
  for (Index i = 0; i < n; ++i) {
    if (!leaving(i)) continue;
    ++count;
    const std::int32_t wall = entered_wall_[p.id[i]];
    (wall >= 0 ? checks_.lost_through_walls : checks_.lost_past_walls) += 1;
    if (checks_.first_lost.happened()) continue;
    checks_.first_lost = event(step, t, p, i);
    checks_.first_lost.where =
        wall >= 0
            ? fmt::format("through wall {}: it had crossed the wall's surface into the solid",
                          settings_.walls[wall].label())
            : std::string("past the walls (over their top or around their ends), without crossing a wall");
  }
  return count;
}

namespace {

void save_event(StateWriter& w, const ParticleEvent& e) {
  w.put(e.step), w.put(e.time), w.put(e.particle), w.put(e.position), w.put(e.speed);
  w.put_string(e.where);
}

void load_event(StateReader& r, ParticleEvent& e) {
  r.get(e.step), r.get(e.time), r.get(e.particle), r.get(e.position), r.get(e.speed);
  e.where = r.get_string();
}

}  // namespace

template <int Dim>
void RunMonitor<Dim>::save_state(StateWriter& w) const {
  w.section("checks");
  w.put_vector(last_position_);
  w.put_vector(entered_wall_);
  w.put(time_), w.put(last_time_);
  const RunChecks& c = checks_;
  w.put(c.wall_entries), w.put(c.lost_through_walls), w.put(c.lost_past_walls);
  for (const ParticleEvent* e : {&c.fastest, &c.over_bound, &c.first_wall_entry, &c.first_lost})
    save_event(w, *e);
}

template <int Dim>
void RunMonitor<Dim>::load_state(StateReader& r) {
  r.section("checks");
  const std::size_t n = last_position_.size();
  r.get_vector(last_position_);
  r.get_vector(entered_wall_);
  if (last_position_.size() != n || entered_wall_.size() != n)
    throw StateError("the checkpoint holds another number of particles than the case builds");
  r.get(time_), r.get(last_time_);
  RunChecks& c = checks_;
  r.get(c.wall_entries), r.get(c.lost_through_walls), r.get(c.lost_past_walls);
  for (ParticleEvent* e : {&c.fastest, &c.over_bound, &c.first_wall_entry, &c.first_lost}) load_event(r, *e);
}

template <int Dim>
std::string RunMonitor<Dim>::first_loss() const {
  const ParticleEvent& e = checks_.first_lost;
  if (!e.happened()) return "";
  return fmt::format("the first, particle {}, left at step {} (t = {:.6g} s) at {:.3g} m/s {}", e.particle,
                     e.step, e.time, e.speed, e.where);
}

template class RunMonitor<2>;
template class RunMonitor<3>;

}  // namespace mps
