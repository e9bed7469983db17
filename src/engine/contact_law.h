// The PFC linear contact model, composed from small parts (normal, tangential, rolling,
// damping), written as plain inline functions with no host-only code so a CUDA backend can
// share them (SCARP_HD expands to __host__ __device__ under nvcc).  Each function is a law with an
// analytic answer and is tested on its own in tests/engine/test_contact_law.cpp.
#pragma once

#include <cmath>

#if defined(__CUDACC__)
#define SCARP_HD __host__ __device__
#else
#define SCARP_HD
#endif

namespace scarp::law {

// Two springs in series (PFC: a contact's stiffness from the two balls', or ball and wall).
// A zero stiffness on either side gives zero (no contact stiffness).
SCARP_HD inline double series(double a, double b) {
  const double s = a + b;
  return s > 0.0 ? a * b / s : 0.0;
}

// Contact friction coefficient: the smaller of the two (PFC convention).
SCARP_HD inline double pair_friction(double mu_a, double mu_b) { return mu_a < mu_b ? mu_a : mu_b; }

// Normal part: linear spring on the overlap, no tension.  overlap > 0 means touching.
SCARP_HD inline double normal_force(double kn, double overlap) {
  return overlap > 0.0 ? kn * overlap : 0.0;
}

// Tangential part: incremental shear force, dFs = -Ks dUs, capped by Coulomb slip at mu*Fn.
// In 2D the shear force is a scalar along the contact tangent t = (-n_y, n_x); storing it as a
// scalar on the tangent that turns with the contact is exactly PFC's "rotate the shear force
// with the contact plane".  dus is the tangential relative displacement increment of the
// second body with respect to the first, along t.  Returns the new shear force.
SCARP_HD inline double shear_force(double fs_old, double ks, double dus, double mu, double fn) {
  double fs = fs_old - ks * dus;
  const double cap = mu * fn;
  if (fs > cap) fs = cap;
  if (fs < -cap) fs = -cap;
  return fs;
}

// Rolling part (PFC's rrlinear; type C of Ai et al. 2011, without its dashpot): an
// elastic-plastic rolling moment.  The effective radius of a pair is the two radii in series
// (1/Rbar = 1/R1 + 1/R2; ball-wall: the ball's radius), the rolling stiffness kr = ks Rbar^2
// (ks the contact's shear stiffness), and the moment changes by -kr dtheta, dtheta the
// increment of the second body's rotation relative to the first's, capped at mu_r Rbar Fn.
// It is the moment on the second body (the first gets minus it): two bodies that turn
// together load nothing, and a ball rolling on another without slip turns against it.
SCARP_HD inline double effective_radius(double r1, double r2) { return series(r1, r2); }
SCARP_HD inline double rolling_stiffness(double ks, double rbar) { return ks * (rbar * rbar); }
SCARP_HD inline double rolling_moment(double m_old, double kr, double dtheta, double mu_r,
                                      double rbar, double fn) {
  double m = m_old - kr * dtheta;
  const double cap = (mu_r * rbar) * fn;
  if (m > cap) m = cap;
  if (m < -cap) m = -cap;
  return m;
}

// sign with sign(0) = 0, as PFC's local damping requires.
SCARP_HD inline double sign0(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// PFC local damping on one degree of freedom: F_d = -alpha |F| sign(v), F the unbalanced force.
// Returns F + F_d.
// Written with copysign and a select (equal to f - alpha |f| sign0(v) bit for bit) so that it
// compiles without branches.
SCARP_HD inline double locally_damped(double f, double v, double alpha) {
  const double d = std::copysign(alpha * std::fabs(f), v);
  return f - (v == 0.0 ? 0.0 : d);
}

// Critical time step of one degree of freedom (mass or inertia m on summed stiffness k).
SCARP_HD inline double critical_step_squared(double m, double k) { return k > 0.0 ? m / k : INFINITY; }
SCARP_HD inline double critical_step(double m, double k) { return std::sqrt(critical_step_squared(m, k)); }

// Closest point on segment (ax,ay)-(bx,by) to point (px,py): writes it to (cx,cy).  A point
// beyond an end maps to that endpoint, so a disk touching a segment's end contacts the endpoint.
SCARP_HD inline void closest_on_segment(double ax, double ay, double bx, double by, double px,
                                        double py, double& cx, double& cy) {
  const double ex = bx - ax, ey = by - ay;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / len2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  cx = ax + t * ex;
  cy = ay + t * ey;
}

}  // namespace scarp::law
