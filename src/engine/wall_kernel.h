// The ball-wall contact, composed from the same contact-law parts as the ball-ball kernel
// (contact_law.h): the PFC linear model with the wall's stiffness in series with the ball's,
// incremental Coulomb-capped shear, no tension.  Plain inline functions with no host-only code
// (SCARP_HD), like the ball-ball kernel, so a CUDA port shares them.
//
// Walls that bound one region meet at points: the ends of two walls at a corner, or the end of
// one wall on the face of another (a T-junction: the fault block's corner sliding along the
// footwall's face).  Each wall, taken alone, treats its ends as round caps (a ball past the end
// of a segment touches the end point), so near such a point a ball would touch the boundary
// twice and get twice the force.  resolve_wall_contacts counts every point of a boundary once:
//   1. a ball whose centre is behind a one-sided wall (Wall::side) does not touch it;
//   2. a contact at a wall's end point P is dropped when the ball touches, at an inside point,
//      the face of another wall whose segment passes through P (within a tolerance): that face
//      already is the contact (a concave corner, a T-junction, or a convex corner where the
//      ball lies in the other face's strip);
//   3. of two contacts at the same end point (two walls sharing a corner, the ball in the
//      corner's own region), the first candidate keeps it.
// The candidates of a ball are in ascending wall index, so the choice is deterministic.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "engine/contact_law.h"
#include "engine/wall.h"

namespace scarp::kernel {

// Two points closer than this fraction of the ball's radius are the same point (the ends of
// walls that move together stay equal bit for bit; one sliding along another stays on it to
// rounding, about 1e-12 m after 1e6 steps).
inline constexpr double kSamePointFraction = 1e-6;

// A ball's centre against one wall segment.  No default member values: the integrator keeps
// a stack array of these per ball near a wall, and wall_geometry sets every field.
struct WallGeometry {
  double cx, cy;  // the closest point of the segment (law::closest_on_segment)
  double d2;      // squared distance from the centre to it
  double px, py;  // the end point itself, for an end contact
  int end;        // 0: inside the segment (a face contact); 1: at end a; 2: at end b
  bool front;     // the centre is on the wall's side (always, for a two-sided wall)
};

SCARP_HD inline WallGeometry wall_geometry(const Wall& w, double x, double y) {
  WallGeometry g;
  const double ex = w.bx - w.ax, ey = w.by - w.ay;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((x - w.ax) * ex + (y - w.ay) * ey) / len2 : 0.0;
  g.end = t <= 0.0 ? 1 : (t >= 1.0 ? 2 : 0);
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);  // as law::closest_on_segment, bit for bit
  g.cx = w.ax + t * ex;
  g.cy = w.ay + t * ey;
  const double dx = x - g.cx, dy = y - g.cy;
  g.d2 = dx * dx + dy * dy;
  g.px = g.end == 2 ? w.bx : w.ax;
  g.py = g.end == 2 ? w.by : w.ay;
  g.front = true;
  if (w.side != 0) {
    const double c = ex * (y - w.ay) - ey * (x - w.ax);  // > 0: the centre is left of a->b
    g.front = w.side > 0 ? c > 0.0 : c < 0.0;
  }
  return g;
}

// Point p lies on segment w (within tol).
SCARP_HD inline bool on_segment(const Wall& w, double px, double py, double tol) {
  double cx, cy;
  law::closest_on_segment(w.ax, w.ay, w.bx, w.by, px, py, cx, cy);
  const double dx = px - cx, dy = py - cy;
  return dx * dx + dy * dy <= tol * tol;
}

// The ball (centre x, y, radius r) and its candidate walls walls[cand[k]], k < n: fills g[k]
// and live[k] (0: the contact is dropped by the rules above and carries no force; 1: it goes
// through the contact law, which gives no force when the ball does not reach the wall).
SCARP_HD inline void resolve_wall_contacts(const Wall* walls, const int* cand, std::size_t n,
                                           double x, double y, double r, WallGeometry* g,
                                           unsigned char* live) {
  const double r2 = r * r, tol = kSamePointFraction * r;
  for (std::size_t k = 0; k < n; ++k) {
    g[k] = wall_geometry(walls[cand[k]], x, y);
    live[k] = g[k].front ? 1 : 0;
  }
  if (n < 2) return;
  auto touching = [&](std::size_t k) { return g[k].front && g[k].d2 < r2; };
  for (std::size_t k = 0; k < n; ++k) {
    if (g[k].end == 0 || !touching(k)) continue;
    for (std::size_t q = 0; q < n && live[k]; ++q) {
      if (q == k || !touching(q)) continue;
      if (g[q].end == 0) {
        if (on_segment(walls[cand[q]], g[k].px, g[k].py, tol)) live[k] = 0;  // rule 2
      } else if (q < k) {
        const double dx = g[q].px - g[k].px, dy = g[q].py - g[k].py;
        if (dx * dx + dy * dy <= tol * tol) live[k] = 0;  // rule 3
      }
    }
  }
}

// The force of one live ball-wall contact on the ball, and the new shear history.
struct WallForce {
  double fn = 0, fs = 0;  // normal (>= 0) and shear force, N
  double fx = 0, fy = 0;  // the force on the ball, N
  double tq = 0;          // its moment about the ball's centre, N m
  double mr = 0;          // the rolling moment on the ball, N m (in tq; 0 when wl.mu_r = 0)
};

// Ball: centre (x, y), radius r, velocity (vx, vy), spin w, stiffnesses kn, ks, friction mu;
// the wall moves at (wvx, wvy) without turning; fs_old and mr_old its shear and rolling
// history; h the time step.  The ball-ball contact (pair_kernel.cpp) is composed from the
// same parts; here the wall is the first body and the ball the second, and the pair's
// effective radius is the ball's.
SCARP_HD inline WallForce wall_force(const WallGeometry& g, const Wall& wl, double x, double y,
                                     double r, double vx, double vy, double w, double kn,
                                     double ks, double mu, double wvx, double wvy,
                                     double fs_old, double mr_old, double h) {
  const double dx = x - g.cx, dy = y - g.cy;
  const double d = std::sqrt(std::max(g.d2, 1e-300)), inv = 1.0 / d;
  const double nx = dx * inv, ny = dy * inv, ov = r - d;
  const double a = r - 0.5 * ov;  // lever arm: the contact point sits mid-overlap
  const double vt = (vx - wvx) * -ny + (vy - wvy) * nx - w * a;
  WallForce f;
  const double kt = law::series(ks, wl.ks);
  f.fn = law::normal_force(law::series(kn, wl.kn), ov);
  f.fs = law::shear_force(fs_old, kt, vt * h, law::pair_friction(mu, wl.mu), f.fn);
  f.fx = f.fn * nx - f.fs * ny;
  f.fy = f.fn * ny + f.fs * nx;
  f.tq = -a * f.fs;
  if (wl.mu_r > 0.0) {  // (skipped otherwise: adding a zero moment could flip a zero's sign)
    f.mr = law::rolling_moment(mr_old, law::rolling_stiffness(kt, r), w * h, wl.mu_r, r, f.fn);
    f.tq = f.tq + f.mr;
  }
  return f;
}

}  // namespace scarp::kernel
