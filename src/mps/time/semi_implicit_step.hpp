#pragma once
/// The semi-implicit MPS step (Koshizuka & Oka 1996) with the source terms of Cheng, Bellezi & Amaro Jr.
#include <memory>
#include <vector>

#include "mps/bodies/rigid_bodies.hpp"
#include "mps/boundary/moving_walls.hpp"
#include "mps/core/particle_set.hpp"
#include "mps/core/stage_timer.hpp"
#include "mps/neighbors/neighbor_search.hpp"
#include "mps/operators/reference_values.hpp"
#include "mps/pressure/pressure_system.hpp"
#include "mps/time/step_settings.hpp"

namespace mps {

/// Reference values of the four operator radii.
struct OperatorReferences {
  ReferenceValues number_density, gradient, divergence, laplacian;
};

/// One time step of the method, as its stages. Owns the neighbour search, the pressure system and the solver,
/// which it reuses from step to step; the particles are passed in and advanced in place.
template <int Dim>
class SemiImplicitStep {
 public:
  /// The step of a case; `walls` are its walls (a wall's index is its particles' group), those with a motion
  /// move; `bodies` its floating bodies (a body's index is its particles' group).
  explicit SemiImplicitStep(const StepSettings<Dim>& settings, std::vector<Wall<Dim>> walls = {},
                            std::vector<RigidBody<Dim>> bodies = {});

  /// The wave makers at t = 0, neighbour lists, number density and free-surface flags at the initial
  /// positions.
  void initialize(ParticleSet<Dim>& p);

  /// What the next step reads of the earlier ones, besides the particles: the neighbour lists (the
  /// positions they were built at), the solver's kept factorisation and the bodies' states (checkpoints).
  void save_state(StateWriter& w) const;
  /// Reads what save_state wrote, after initialize() on the case's particles and loading the particles `p`
  /// of the same checkpoint.
  void load_state(StateReader& r, const ParticleSet<Dim>& p);

  /// Advances the particles by one time step dt.
  StepReport advance(ParticleSet<Dim>& p, const StepForcing& forcing, StageTimer& timer);

  const StepSettings<Dim>& settings() const { return settings_; }
  const OperatorReferences& references() const { return references_; }
  const NeighborSearch<Dim>& neighbors() const { return search_; }
  std::string_view solver_name() const { return solver_->name(); }
  /// The floating bodies' states at the end of the last step.
  std::span<const BodyState<Dim>> body_states() const { return bodies_.states(); }

 private:
  Stencil<Dim> stencil(const ParticleSet<Dim>& p, Real radius_in_l0) const;
  void predict(ParticleSet<Dim>& p, const StepForcing& forcing);
  Index collide(ParticleSet<Dim>& p);
  Index evaluate_density_and_surface(ParticleSet<Dim>& p);
  bool fuses_divergence() const;
  void compute_source(const ParticleSet<Dim>& p);
  void surface_dirichlet(const ParticleSet<Dim>& p, Real gravity_factor);
  SolveStats solve_pressure(ParticleSet<Dim>& p);
  Index correct(ParticleSet<Dim>& p);
  void shift(ParticleSet<Dim>& p);

  StepSettings<Dim> settings_;
  std::vector<Wall<Dim>> walls_;
  MovingWalls<Dim> moving_walls_;
  std::vector<RigidBody<Dim>> body_specs_;
  RigidBodies<Dim> bodies_;
  OperatorReferences references_;
  SourceTerm source_term_;
  PressureEquation equation_;
  NeighborSearch<Dim> search_;
  std::unique_ptr<LinearSolver> solver_;
  PressureSystem system_;
  std::vector<Real> start_density_;  // n^t of the divergence-free terms
  std::vector<Real> source_;
  std::vector<Real> divergence_;  // <div u*> of the DF terms, evaluated with n* when fuses_divergence()
  std::vector<Real>
      surface_pressure_;  // Dirichlet P of the free-surface particles (extrapolated), else empty
  std::vector<Vec<Dim>> scratch_vectors_;
  CollisionScratch<Dim> collision_scratch_;
};

extern template class SemiImplicitStep<2>;
extern template class SemiImplicitStep<3>;

}  // namespace mps
