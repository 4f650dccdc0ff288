// The control laws of MODEL.md sections 7 and 8, as pure functions of plain values.
#include "herd/laws.hpp"

#include <algorithm>
#include <cmath>

namespace herd {

double beta(double e, double eps_d) {
  const double a = std::abs(e);
  if (a <= eps_d) return 0.0;
  if (a < 2.0 * eps_d) return (a - eps_d) / eps_d;
  return 1.0;
}

Vec2 psi(const Vec2& c_F, const Vec2& p_s, double eta) { return eta * unit(c_F - p_s); }

Vec2 leader_velocity(const Vec2& psi, double v_max) { return v_max * psi; }

Vec2 one_dof_velocity(const Vec2& p_i, const Vec2& p_j, double d_ij, const Vec2& psi,
                      double eps_d, double v_max) {
  const Vec2 to_j = p_j - p_i;
  const double e = to_j.norm() - d_ij;
  // sign(e) * unit(p_j - p_i): towards j when too far, away from j when too close.
  const Vec2 dbar = (e > 0.0 ? 1.0 : (e < 0.0 ? -1.0 : 0.0)) * unit(to_j);
  const Vec2 s = beta(e, eps_d) * dbar + psi;
  return v_max * std::min(1.0, s.norm()) * unit(s);
}

Vec2 follower_target(const Vec2& p_j, double d_ij, const Vec2& p_l, double d_il, int side) {
  if (const auto points = circle_intersections({p_j, d_ij}, {p_l, d_il}))
    return side >= 0 ? points->first : points->second;
  const double total = d_ij + d_il;
  const double fraction = total > 0.0 ? d_ij / total : 0.5;
  return p_j + fraction * (p_l - p_j);
}

Vec2 follower_velocity(const Vec2& p_i, const Vec2& target, double eps_f, double v_max) {
  const Vec2 to_target = target - p_i;
  return v_max * std::min(1.0, to_target.norm() / eps_f) * unit(to_target);
}

Vec2 dog_lambda(const Vec2& p_s, const Vec2& c_F, double R) {
  if ((p_s - c_F).norm() < 2.0 * R) return -unit(c_F - p_s);
  return Vec2::Zero();
}

Vec2 pbar(const Vec2& c_F, const Vec2& p_d, double R) { return c_F + 2.0 * R * unit(c_F - p_d); }

Vec2 positioning_velocity(const Vec2& p_s, const Vec2& c_F, const Vec2& p_d, double R, double k) {
  const Vec2 mu = unit(pbar(c_F, p_d, R) - p_s);
  return k * unit(mu + dog_lambda(p_s, c_F, R));
}

Vec2 pushing_velocity(const Vec2& p_s, const Vec2& c_F, const Vec2& p_d, double R, double eta_bar,
                      double k) {
  const Vec2 mu_prime = -unit(p_d - p_s);
  const Vec2 xi = eta_bar * unit(c_F - p_s);
  return k * unit(mu_prime + xi + dog_lambda(p_s, c_F, R));
}

Vec2 clamp_speed(const Vec2& v, double v_max) {
  const double n = v.norm();
  if (n <= v_max) return v;
  return v * (v_max / n);
}

}  // namespace herd
