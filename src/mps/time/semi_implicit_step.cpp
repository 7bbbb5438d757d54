#include "mps/time/semi_implicit_step.hpp"

#include "mps/core/parallel.hpp"
#include "mps/pressure/free_surface.hpp"
#include "mps/pressure/pressure_gradient.hpp"

namespace mps {

namespace {

template <int Dim>
std::vector<Real> kernel_radii_in_metres(const StepSettings<Dim>& s) {
  const Real l0 = s.spacing;
  return {s.radii.number_density * l0, s.radii.gradient * l0, s.radii.divergence * l0,
          s.radii.laplacian * l0};
}

}  // namespace

template <int Dim>
SemiImplicitStep<Dim>::SemiImplicitStep(const StepSettings<Dim>& settings, std::vector<Wall<Dim>> walls,
                                        std::vector<RigidBody<Dim>> bodies)
    : settings_(settings),
      walls_(std::move(walls)),
      body_specs_(std::move(bodies)),
      search_(kernel_radii_in_metres(settings), NeighborSettings{settings.neighbor_skin * settings.spacing}),
      solver_(make_linear_solver(settings.solver)) {
  const Real l0 = settings_.spacing;
  references_.number_density = lattice_reference<Dim>(settings_.radii.number_density * l0, l0);
  references_.gradient = lattice_reference<Dim>(settings_.radii.gradient * l0, l0);
  references_.divergence = lattice_reference<Dim>(settings_.radii.divergence * l0, l0);
  references_.laplacian = lattice_reference<Dim>(settings_.radii.laplacian * l0, l0);
  source_term_ = make_source_term(settings_.source, settings_.density, settings_.dt, l0);
  const auto& lap = references_.laplacian;
  equation_.laplacian_coefficient = 2.0 * Dim / (lap.lambda * lap.n0);
  equation_.compressibility = settings_.alpha * settings_.density / (settings_.dt * settings_.dt);
}

template <int Dim>
Stencil<Dim> SemiImplicitStep<Dim>::stencil(const ParticleSet<Dim>& p, Real radius_in_l0) const {
  const Real r = radius_in_l0 * settings_.spacing;
  return {std::span<const Vec<Dim>>(p.position.data(), p.n_active()), search_.list(r), Weight(r)};
}

template <int Dim>
void SemiImplicitStep<Dim>::initialize(ParticleSet<Dim>& p) {
  moving_walls_ = MovingWalls<Dim>(walls_, p);
  moving_walls_.place(p, 0);
  bodies_ = RigidBodies<Dim>(body_specs_, p, settings_.spacing);
  bodies_.place(p);
  search_.update(p, true, true);
  evaluate_density_and_surface(p);
}

template <int Dim>
void SemiImplicitStep<Dim>::save_state(StateWriter& w) const {
  search_.save_state(w);
  solver_->save_state(w);
  bodies_.save_state(w);
  moving_walls_.save_state(w);
}

template <int Dim>
void SemiImplicitStep<Dim>::load_state(StateReader& r, const ParticleSet<Dim>& p) {
  search_.load_state(r, p);
  solver_->load_state(r);
  bodies_.load_state(r);
  moving_walls_.load_state(r);
}

template <int Dim>
StepReport SemiImplicitStep<Dim>::advance(ParticleSet<Dim>& p, const StepForcing& forcing,
                                          StageTimer& timer) {
  StepReport report;
  const Index builds_before = search_.n_builds();
  auto t = StageTimer::Clock::now();

  // 0. Neighbour lists valid at r^t (particles renumbered in cell order when they are rebuilt); n^t for DF
  // terms
  search_.update(p, true);
  t = timer.add(Stage::neighbor_search, t);
  if (source_term_.uses_start_density) {
    const auto s = stencil(p, settings_.radii.number_density);
    start_density_.resize(p.n_active());
    parallel_for(p.n_active(), [&](Index i) { start_density_[i] = number_density_at(i, s); });
    t = timer.add(Stage::number_density, t);
  }

  // 1. Prediction: the wave makers at t + dt, the bodies where their velocities take them; u* = u + dt (nu
  // <lap u> + g), r* = r + dt u*; then the collisions on (u*, r*), so that close approaches are resolved
  // before the PPE sees them
  // (docs/validation.md: with collisions only after the correction, the divergence-free terms stopped
  // colliding pairs by an impulsive pressure that overshoots, and O-PND-DF and O-PND-DF-HG threw particles
  // out of the dam break)
  // an absorbing paddle's correction from its gauge at t (none otherwise), then every moving wall at t + dt
  moving_walls_.absorb(p, forcing.time, settings_.dt, settings_.spacing);
  moving_walls_.place(p, forcing.time + settings_.dt);
  bodies_.predict(p, settings_.dt);
  predict(p, forcing);
  t = timer.add(Stage::prediction, t);
  search_.update(p, false);
  t = timer.add(Stage::neighbor_search, t);
  if (settings_.collision.enabled) {
    report.collisions = collide(p);
    t = timer.add(Stage::prediction, t);
    if (report.collisions > 0) search_.update(p, false);  // collisions move particles by dt du
    t = timer.add(Stage::neighbor_search, t);
  }

  // 2. Number density n* at r*, free-surface flags (and the DF terms' <div u*>, in the same pass over the
  // rows)
  report.surface_particles = evaluate_density_and_surface(p);
  t = timer.add(Stage::number_density, t);

  // 3. PPE: <lap P> - alpha rho / dt^2 P = source, P given on the free surface (0, or carried to where the
  // fluid ends with the last step's inner gradient or with the hydrostatic one)
  compute_source(p);
  surface_dirichlet(p, forcing.gravity_factor);
  const auto lap = stencil(p, settings_.radii.laplacian);
  const auto* kind = p.kind.data();
  const auto* surface = p.free_surface.data();
  assemble_pressure_system<Dim>(
      p.n_active(), lap, equation_, source_, p.pressure,
      [&](Index i) { return carries_pressure(kind[i]) && !surface[i]; },
      [&](Index j) { return carries_pressure(kind[j]); }, system_, surface_pressure_);
  if (settings_.solver.method == SolverMethod::cg_two_level)
    assign_aggregates<Dim>(lap.x, settings_.solver.coarse_cell * settings_.spacing,
                           settings_.radii.laplacian * settings_.spacing, system_,
                           search_.cells().axis_order());
  report.unknowns = system_.n_unknowns();
  t = timer.add(Stage::ppe_assembly, t);
  report.solve = solve_pressure(p);
  t = timer.add(Stage::ppe_solve, t);

  // 4. Correction: u = u* - dt / rho <grad P>, r = r* + dt (u - u*); then the collisions again, so that the
  // pressure's own push cannot drive a particle into a wall or another particle unchecked; the damping zones
  report.gradient_fallbacks = correct(p);
  if (settings_.collision.enabled) report.collisions += collide(p);
  if (forcing.damping > 0) {
    const Real keep = 1 - forcing.damping;
    parallel_for(p.n_active(), [&](Index i) {
      if (kind[i] == ParticleKind::fluid) p.velocity[i] *= keep;
    });
  }
  // passive absorption: the velocities relaxed in the damping zones (none unless the case has them)
  apply_damping_zones<Dim>(p, settings_.damping_zones, settings_.dt);
  t = timer.add(Stage::correction, t);

  // 5. Shifting (off unless the case asks): fluid particles down the concentration gradient
  if (settings_.shifting.coefficient > 0) {
    shift(p);
    t = timer.add(Stage::correction, t);
  }

  // 6. Bodies: the fluid's pressure force and moment, their new velocities (contacts resolved), their
  // particles moved rigidly
  if (!bodies_.empty()) {
    const ContactSettings contact{settings_.collision.distance * settings_.spacing,
                                  settings_.collision.restitution, settings_.collision.passes};
    // grad P at a body particle: the consistent corrected form, exact for the linear field of still water
    const auto grad = stencil(p, settings_.radii.gradient);
    GradientSettings consistent = settings_.gradient;
    consistent.method = GradientMethod::corrected;
    consistent.reference = GradientReference::own;
    const Real n0 = references_.gradient.n0;
    const auto gradient = [&](Index i) {
      return pressure_gradient_at(i, grad, std::span<const Real>(p.pressure), n0, consistent,
                                  [kind](Index j) { return carries_pressure(kind[j]); })
          .gradient;
    };
    report.body_contacts =
        bodies_.advance(p, settings_.dt, forcing.gravity_factor * settings_.gravity, forcing.damping,
                        search_.list(settings_.radii.number_density * settings_.spacing), contact, gradient);
    timer.add(Stage::bodies, t);
  }
  report.list_builds = search_.n_builds() - builds_before;
  return report;
}

template <int Dim>
void SemiImplicitStep<Dim>::predict(ParticleSet<Dim>& p, const StepForcing& forcing) {
  const auto lap = stencil(p, settings_.radii.laplacian);
  const auto& ref = references_.laplacian;
  const Real viscous = settings_.kinematic_viscosity * 2.0 * Dim / (ref.lambda * ref.n0);
  const Vec<Dim> g = forcing.gravity_factor * settings_.gravity;
  const Real dt = settings_.dt;
  const std::span<const Vec<Dim>> u(p.velocity.data(), p.n_active());
  auto& accel = scratch_vectors_;
  accel.resize(p.n_active());
  parallel_for(p.n_active(), [&](Index i) {
    accel[i] = p.kind[i] == ParticleKind::fluid ? Vec<Dim>(viscous * laplacian_sum_at(i, lap, u) + g)
                                                : Vec<Dim>::Zero();
  });
  parallel_for(p.n_active(), [&](Index i) {
    if (p.kind[i] != ParticleKind::fluid) return;
    p.velocity[i] += dt * accel[i];
    p.position[i] += dt * p.velocity[i];
  });
}

template <int Dim>
Index SemiImplicitStep<Dim>::collide(ParticleSet<Dim>& p) {
  const auto& c = settings_.collision;
  return apply_collisions<Dim>(p.n_active(), std::span<Vec<Dim>>(p.position.data(), p.n_active()),
                               std::span<Vec<Dim>>(p.velocity.data(), p.n_active()), p.kind,
                               search_.list(settings_.radii.number_density * settings_.spacing),
                               c.distance * settings_.spacing, c.restitution, settings_.dt, c.passes,
                               collision_scratch_);
}

template <int Dim>
bool SemiImplicitStep<Dim>::fuses_divergence() const {
  return source_term_.divergence != 0 && settings_.radii.divergence == settings_.radii.number_density;
}

template <int Dim>
Index SemiImplicitStep<Dim>::evaluate_density_and_surface(ParticleSet<Dim>& p) {
  const auto s = stencil(p, settings_.radii.number_density);
  if (fuses_divergence()) {
    // the DF terms' <div u*> in the same pass (the same row and positions; compute_source takes it)
    const std::span<const Vec<Dim>> u(p.velocity.data(), p.n_active());
    const Real n0_div = references_.divergence.n0;
    divergence_.resize(p.n_active());
    parallel_for(p.n_active(), [&](Index i) {
      if (!carries_pressure(p.kind[i])) {
        p.number_density[i] = number_density_at(i, s);
        return;
      }
      const auto d = density_and_divergence_at(i, s, u, n0_div);
      p.number_density[i] = d.density;
      divergence_[i] = d.divergence;
    });
  } else {
    parallel_for(p.n_active(), [&](Index i) { p.number_density[i] = number_density_at(i, s); });
  }
  return detect_free_surface<Dim>(p.n_active(), p.kind, s, p.number_density, references_.number_density.n0,
                                  settings_.spacing, settings_.free_surface, p.free_surface);
}

template <int Dim>
void SemiImplicitStep<Dim>::compute_source(const ParticleSet<Dim>& p) {
  const Index n = p.n_active();
  source_.resize(n);
  const Real n0 = references_.number_density.n0;
  const std::span<const Real> density = source_term_.uses_start_density
                                            ? std::span<const Real>(start_density_)
                                            : std::span<const Real>(p.number_density);
  if (source_term_.divergence == 0) {
    parallel_for(n, [&](Index i) { source_[i] = source_term_.at(density[i], n0, 0); });
    return;
  }
  if (fuses_divergence()) {  // evaluated with n* (evaluate_density_and_surface)
    parallel_for(n, [&](Index i) {
      source_[i] = carries_pressure(p.kind[i]) ? source_term_.at(density[i], n0, divergence_[i]) : 0;
    });
    return;
  }
  const auto div = stencil(p, settings_.radii.divergence);
  const std::span<const Vec<Dim>> u(p.velocity.data(), n);
  const Real n0_div = references_.divergence.n0;
  parallel_for(n, [&](Index i) {
    source_[i] =
        carries_pressure(p.kind[i]) ? source_term_.at(density[i], n0, divergence_at(i, div, u, n0_div)) : 0;
  });
}

template <int Dim>
void SemiImplicitStep<Dim>::surface_dirichlet(const ParticleSet<Dim>& p, Real gravity_factor) {
  if (settings_.free_surface.pressure == SurfacePressure::zero) {
    surface_pressure_.clear();
    return;
  }
  // the surface half a spacing beyond each surface particle; the gradient is rho g (hydrostatic) or that of
  // its inner neighbours in the last step's pressure (extrapolated: a lag of one step)
  const auto s = stencil(p, settings_.radii.gradient);
  const auto* kind = p.kind.data();
  const auto* surface = p.free_surface.data();
  const auto inner = [&](Index j) { return carries_pressure(kind[j]) && !surface[j]; };
  const Real offset = 0.5 * settings_.spacing;
  surface_pressure_.resize(p.n_active());
  if (settings_.free_surface.pressure == SurfacePressure::hydrostatic) {
    const Vec<Dim> g = gravity_factor * settings_.gravity;
    parallel_for(p.n_active(), [&](Index i) {
      surface_pressure_[i] =
          surface[i] && carries_pressure(kind[i])
              ? hydrostatic_surface_pressure<Dim>(i, s, offset, settings_.density, g, inner)
              : 0;
    });
    return;
  }
  parallel_for(p.n_active(), [&](Index i) {
    surface_pressure_[i] =
        surface[i] && carries_pressure(kind[i])
            ? extrapolated_surface_pressure<Dim>(i, s, std::span<const Real>(p.pressure), offset, inner)
            : 0;
  });
}

template <int Dim>
SolveStats SemiImplicitStep<Dim>::solve_pressure(ParticleSet<Dim>& p) {
  const SolveStats stats = solver_->solve(system_.matrix, system_.rhs, system_.solution, system_.coarse());
  const bool given = !surface_pressure_.empty();
  parallel_for(p.n_active(), [&](Index i) {
    const Index r = system_.row_of[i];
    p.pressure[i] = r >= 0 ? system_.solution[r] : given ? surface_pressure_[i] : 0;
  });
  return stats;
}

template <int Dim>
Index SemiImplicitStep<Dim>::correct(ParticleSet<Dim>& p) {
  const auto grad = stencil(p, settings_.radii.gradient);
  const Real n0 = references_.gradient.n0;
  const Real dt = settings_.dt;
  const Real scale = dt / settings_.density;
  const auto* kind = p.kind.data();
  const auto pressure_carrier = [kind](Index j) { return carries_pressure(kind[j]); };
  auto& gradient = scratch_vectors_;
  gradient.resize(p.n_active());
  const Index fallbacks = parallel_sum<Index>(p.n_active(), [&](Index i) -> Index {
    if (kind[i] != ParticleKind::fluid) return 0;
    const auto g = pressure_gradient_at(i, grad, std::span<const Real>(p.pressure), n0, settings_.gradient,
                                        pressure_carrier, p.free_surface[i] != 0);
    gradient[i] = g.gradient;
    return g.fell_back ? 1 : 0;
  });
  parallel_for(p.n_active(), [&](Index i) {
    if (kind[i] != ParticleKind::fluid) return;
    const Vec<Dim> du = -scale * gradient[i];
    p.velocity[i] += du;
    p.position[i] += dt * du;
  });
  return fallbacks;
}

template <int Dim>
void SemiImplicitStep<Dim>::shift(ParticleSet<Dim>& p) {
  const auto s = stencil(p, settings_.radii.number_density);
  const Real n0 = references_.number_density.n0;
  auto& dr = scratch_vectors_;
  dr.resize(p.n_active());
  parallel_for(p.n_active(), [&](Index i) {
    dr[i] = shift_at<Dim>(i, s, p.kind, p.free_surface, n0, settings_.spacing, settings_.shifting);
  });
  parallel_for(p.n_active(), [&](Index i) { p.position[i] += dr[i]; });
}

template class SemiImplicitStep<2>;
template class SemiImplicitStep<3>;

}  // namespace mps
