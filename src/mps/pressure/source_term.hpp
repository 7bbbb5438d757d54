#pragma once
/// The pressure source terms of Cheng, Bellezi & Amaro Jr. (Table 1): the PND deviation term, original or
/// with the physical time step delta_t = l0 / c_s, with or without the divergence-free term.
#include "mps/core/types.hpp"

namespace mps {

/// Which time scale the PND-deviation term uses.
enum class DensityTerm {
  original,  ///< gamma rho / dt^2 (n0 - n_i) / n0 (paper Eq. 1)
  proposed,  ///< c_s^2 rho / l0^2 (n0 - n_i) / n0: dt replaced by delta_t = l0 / c_s (paper Eq. 5)
};

struct SourceSettings {
  DensityTerm density_term =
      DensityTerm::proposed;    ///< with the next two: P-PND-DF-HG, the recommended scheme
  bool divergence_free = true;  ///< add the divergence-free term and use n^t (paper Eqs. 6-7)
  Real gamma = 0.01;            ///< relaxation coefficient of the original term [-]
  Real c_s = 2.0;               ///< propagation speed of the proposed term [m/s]
};

/// Coefficients of one source term: source_i = density (n0 - n_i) / n0 + divergence <div u*>_i.
struct SourceTerm {
  Real density = 0;     ///< gamma rho / dt^2, or rho / delta_t^2 = c_s^2 rho / l0^2 [kg m^-3 s^-2]
  Real divergence = 0;  ///< rho / dt, or rho / delta_t = c_s rho / l0; 0 without the DF term [kg m^-3 s^-1]
  bool uses_start_density = false;  ///< n_i is n^t (start of step) instead of n* (predicted positions)

  Real at(Real n_i, Real n0, Real div_u) const { return density * (n0 - n_i) / n0 + divergence * div_u; }
};

/// The source term of `s` for density `rho` [kg/m^3], numerical step `dt` [s] and spacing `l0` [m]:
///   O-PND     gamma rho/dt^2 (n0 - n*)/n0                 P-PND     c_s^2 rho/l0^2 (n0 - n*)/n0
///   O-PND-DF  gamma rho/dt^2 (n0 - n^t)/n0 + rho/dt div   P-PND-DF  c_s^2 rho/l0^2 (n0 - n^t)/n0 + c_s
///   rho/l0 div
inline SourceTerm make_source_term(const SourceSettings& s, Real rho, Real dt, Real l0) {
  SourceTerm t;
  if (s.density_term == DensityTerm::original) {
    t.density = s.gamma * rho / (dt * dt);
    t.divergence = s.divergence_free ? rho / dt : 0;
  } else {
    const Real delta_t = l0 / s.c_s;  // physical time step of the paper's section 2.2
    t.density = rho / (delta_t * delta_t);
    t.divergence = s.divergence_free ? rho / delta_t : 0;
  }
  t.uses_start_density = s.divergence_free;
  return t;
}

}  // namespace mps
