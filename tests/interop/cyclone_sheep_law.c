/* The sheep's laws (docs/model.md): leader, one degree of freedom, ordinary follower. */
#include "cyclone_sheep.h"

#include <math.h>

static Point sub(Point a, Point b) { return (Point){a.x - b.x, a.y - b.y}; }
static Point add(Point a, Point b) { return (Point){a.x + b.x, a.y + b.y}; }
static Point scale(double k, Point a) { return (Point){k * a.x, k * a.y}; }
static double norm(Point a) { return sqrt(a.x * a.x + a.y * a.y); }
static Point unit(Point a) {
  const double n = norm(a);
  return n >= 1e-12 ? (Point){a.x / n, a.y / n} : (Point){0.0, 0.0};
}

static double beta(double e, double eps_d) {
  const double a = fabs(e);
  return a <= eps_d ? 0.0 : a < 2.0 * eps_d ? (a - eps_d) / eps_d : 1.0;
}

/* The point on C(p_j, d_j) and C(p_l, d_l) on the follower's side of j -> l; the point between
 * them, in proportion, when the circles do not meet. */
static Point follower_target(Point p_j, double d_j, Point p_l, double d_l, int side) {
  const Point ab = sub(p_l, p_j);
  const double d = norm(ab);
  const double tol = 1e-12 * fmax(1.0, fmax(d_j, d_l));
  if (d >= 1e-12 && !(d > d_j + d_l + tol || d < fabs(d_j - d_l) - tol)) {
    const double along = (d * d + d_j * d_j - d_l * d_l) / (2.0 * d);
    const double h = sqrt(fmax(0.0, d_j * d_j - along * along));
    const Point u = {ab.x / d, ab.y / d}, left = {-u.y, u.x};
    const Point base = add(p_j, scale(along, u));
    return side >= 0 ? add(base, scale(h, left)) : sub(base, scale(h, left));
  }
  const double total = d_j + d_l;
  return add(p_j, scale(total > 0.0 ? d_j / total : 0.5, ab));
}

Point sheep_velocity(const SheepPart *s, Point self, const Point seen[2], const Point *dog, const Point *c_F) {
  const Point psi = dog && c_F ? scale(s->eta, unit(sub(*c_F, *dog))) : (Point){0.0, 0.0};
  if (s->ntargets == 0) return scale(s->v_max, psi);
  if (s->ntargets == 1) {
    const Point to_j = sub(seen[0], self);
    const double e = norm(to_j) - s->d[0];
    const Point dbar = scale(e > 0.0 ? 1.0 : (e < 0.0 ? -1.0 : 0.0), unit(to_j));
    const Point v = add(scale(beta(e, s->eps_d), dbar), psi);
    return scale(s->v_max * fmin(1.0, norm(v)), unit(v));
  }
  const Point to_target = sub(follower_target(seen[0], s->d[0], seen[1], s->d[1], s->side), self);
  return scale(s->v_max * fmin(1.0, norm(to_target) / s->eps_f), unit(to_target));
}
