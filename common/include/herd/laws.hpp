// The control laws of MODEL.md sections 7 and 8, as pure functions of plain values.
#pragma once

#include "herd/geometry.hpp"

namespace herd {

/// Gains and tolerances of the laws (MODEL.md defaults); the scenario's `control:` section.
struct ControlParams {
  double eta = 1.0;           ///< weight of psi, the push away from the sheepdog, in [0, 1]
  double eta_bar = 1.5;       ///< sheepdog's attraction to the formation while pushing, > 1
  double eps_d = 0.01;        ///< dead band of beta, metres
  double eps_f = 0.05;        ///< slow-down radius of an ordinary follower, metres
  double tol_position = 0.1;  ///< positioning -> pushing when ||p_s - pbar|| < tol_position, metres
  double tol_waypoint = 0.2;  ///< waypoint reached when ||c_F - p_d|| < tol_waypoint, metres
};

// ---- sheep (section 8) ----

/// beta(e): 0 inside the dead band |e| <= eps_d, a linear ramp up to 2 eps_d, then 1.
double beta(double e, double eps_d);

/// psi = eta * unit(c_F - p_s): the push away from an observed sheepdog.
Vec2 psi(const Vec2& c_F, const Vec2& p_s, double eta);

/// Leader (2 DOF): v = v_max * psi.
Vec2 leader_velocity(const Vec2& psi, double v_max);

/// Coleader or first follower (1 DOF) keeping d_ij to target j:
/// s = beta(e) dbar + psi, v = v_max * min(1, ||s||) * unit(s).
Vec2 one_dof_velocity(const Vec2& p_i, const Vec2& p_j, double d_ij, const Vec2& psi,
                      double eps_d, double v_max);

/// Target point of an ordinary follower: the intersection of C(p_j, d_ij) and C(p_l, d_il) on
/// side `side` of the directed line j -> l (+1 left, -1 right, as in the desired shape); when
/// the circles do not meet, the point on segment j-l at fraction d_ij / (d_ij + d_il) from j.
Vec2 follower_target(const Vec2& p_j, double d_ij, const Vec2& p_l, double d_il, int side);

/// Ordinary follower (0 DOF): v = v_max * min(1, ||target - p_i|| / eps_f) * unit(target - p_i).
Vec2 follower_velocity(const Vec2& p_i, const Vec2& target, double eps_f, double v_max);

// ---- sheepdog (section 7); R is R_F, k the sheepdog's speed ----

/// lambda = -unit(c_F - p_s) while ||p_s - c_F|| < 2R, else 0: keeps the sheepdog off the formation.
Vec2 dog_lambda(const Vec2& p_s, const Vec2& c_F, double R);

/// pbar = c_F + 2R unit(c_F - p_d): where the sheepdog stands to push c_F towards p_d.
Vec2 pbar(const Vec2& c_F, const Vec2& p_d, double R);

/// First law (positioning): v = k unit(mu + lambda), mu = unit(pbar - p_s).
Vec2 positioning_velocity(const Vec2& p_s, const Vec2& c_F, const Vec2& p_d, double R, double k);

/// Second law (pushing): v = k unit(mu' + xi + lambda), mu' = -unit(p_d - p_s),
/// xi = eta_bar unit(c_F - p_s).
Vec2 pushing_velocity(const Vec2& p_s, const Vec2& c_F, const Vec2& p_d, double R, double eta_bar,
                      double k);

/// Clamps a commanded velocity to speed v_max (MODEL.md section 1).
Vec2 clamp_speed(const Vec2& v, double v_max);

}  // namespace herd
