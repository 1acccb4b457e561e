#pragma once
// Exact solution of the Riemann problem for the ideal-gas Euler equations
// (Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4):
// Newton iteration for the star pressure, then sampling of the self-similar
// solution at any (x, t). Host code: the reference the solver is judged by.
#include <cmath>
#include <stdexcept>
#include <string>

namespace ksph {

struct GasState {
  double rho, v, P;
};

class ExactRiemann {
 public:
  ExactRiemann(GasState left, GasState right, double gamma, double x0 = 0.0)
      : L_(left), R_(right), g_(gamma), x0_(x0) {
    if (!(gamma > 1.0)) throw std::invalid_argument("Riemann solver: gamma must be > 1");
    for (const GasState& s : {L_, R_})
      if (!(s.rho > 0.0) || !(s.P > 0.0))
        throw std::invalid_argument("Riemann solver: density and pressure must be > 0");
    cL_ = std::sqrt(g_ * L_.P / L_.rho);
    cR_ = std::sqrt(g_ * R_.P / R_.rho);
    if (2.0 / (g_ - 1.0) * (cL_ + cR_) <= R_.v - L_.v)
      throw std::invalid_argument("Riemann solver: the initial states generate a vacuum");
    solve_star();
  }

  double p_star() const { return p_star_; }
  double u_star() const { return u_star_; }
  // Density on the left and right of the contact.
  double rho_star_left() const { return star_density(L_, p_star_); }
  double rho_star_right() const { return star_density(R_, p_star_); }

  // The state at position x and time t > 0.
  GasState sample(double x, double t) const {
    if (!(t > 0.0)) return x < x0_ ? L_ : R_;
    const double S = (x - x0_) / t;
    const double g = g_;
    const double g1 = (g - 1.0) / (2.0 * g), g2 = (g + 1.0) / (2.0 * g), g4 = 2.0 / (g - 1.0),
                 g5 = 2.0 / (g + 1.0), g6 = (g - 1.0) / (g + 1.0), g7 = (g - 1.0) / 2.0;
    const double ps = p_star_, us = u_star_;
    if (S <= us) {
      const GasState& K = L_;
      const double c = cL_;
      if (ps > K.P) {  // left shock
        const double SL = K.v - c * std::sqrt(g2 * ps / K.P + g1);
        if (S <= SL) return K;
        return {star_density(K, ps), us, ps};
      }
      if (S <= K.v - c) return K;  // left of the rarefaction head
      const double c_star = c * std::pow(ps / K.P, g1);
      if (S > us - c_star) return {star_density(K, ps), us, ps};
      const double cf = g5 * (c + g7 * (K.v - S));
      return {K.rho * std::pow(cf / c, g4), g5 * (c + g7 * K.v + S), K.P * std::pow(cf / c, 1.0 / g1)};
    }
    const GasState& K = R_;
    const double c = cR_;
    if (ps > K.P) {  // right shock
      const double SR = K.v + c * std::sqrt(g2 * ps / K.P + g1);
      if (S >= SR) return K;
      return {star_density(K, ps), us, ps};
    }
    if (S >= K.v + c) return K;
    const double c_star = c * std::pow(ps / K.P, g1);
    if (S <= us + c_star) return {star_density(K, ps), us, ps};
    const double cf = g5 * (c - g7 * (K.v - S));
    return {K.rho * std::pow(cf / c, g4), g5 * (-c + g7 * K.v + S), K.P * std::pow(cf / c, 1.0 / g1)};
  }

 private:
  // f_K(p) and its derivative (Toro eq. 4.6-4.7, 4.37).
  void pressure_function(const GasState& K, double c, double p, double& f, double& df) const {
    if (p > K.P) {
      const double A = 2.0 / ((g_ + 1.0) * K.rho), B = (g_ - 1.0) / (g_ + 1.0) * K.P;
      const double q = std::sqrt(A / (B + p));
      f = (p - K.P) * q;
      df = q * (1.0 - 0.5 * (p - K.P) / (B + p));
    } else {
      const double pr = p / K.P;
      f = 2.0 * c / (g_ - 1.0) * (std::pow(pr, (g_ - 1.0) / (2.0 * g_)) - 1.0);
      df = 1.0 / (K.rho * c) * std::pow(pr, -(g_ + 1.0) / (2.0 * g_));
    }
  }
  double star_density(const GasState& K, double ps) const {
    const double g6 = (g_ - 1.0) / (g_ + 1.0);
    if (ps > K.P) return K.rho * (ps / K.P + g6) / (g6 * ps / K.P + 1.0);
    return K.rho * std::pow(ps / K.P, 1.0 / g_);
  }
  void solve_star() {
    // two-rarefaction guess (Toro eq. 4.46), always positive
    const double z = (g_ - 1.0) / (2.0 * g_);
    double p = std::pow(
        (cL_ + cR_ - 0.5 * (g_ - 1.0) * (R_.v - L_.v)) / (cL_ / std::pow(L_.P, z) + cR_ / std::pow(R_.P, z)),
        1.0 / z);
    for (int it = 0; it < 100; ++it) {
      double fL, dfL, fR, dfR;
      pressure_function(L_, cL_, p, fL, dfL);
      pressure_function(R_, cR_, p, fR, dfR);
      double p_new = p - (fL + fR + R_.v - L_.v) / (dfL + dfR);
      if (p_new < 0.0) p_new = 1e-3 * p;
      const double change = 2.0 * std::fabs(p_new - p) / (p_new + p);
      p = p_new;
      if (change < 1e-14) break;
    }
    double fL, dfL, fR, dfR;
    pressure_function(L_, cL_, p, fL, dfL);
    pressure_function(R_, cR_, p, fR, dfR);
    p_star_ = p;
    u_star_ = 0.5 * (L_.v + R_.v) + 0.5 * (fR - fL);
  }

  GasState L_, R_;
  double g_, x0_;
  double cL_ = 0, cR_ = 0, p_star_ = 0, u_star_ = 0;
};

}  // namespace ksph
