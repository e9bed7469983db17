#include "analysis/curvature.h"

#include <algorithm>
#include <stdexcept>

namespace scarp::analysis {
namespace {

void check_sorted(Values x, Values y, const char* who) {
  if (x.size() != y.size()) throw std::invalid_argument(std::string(who) + ": size mismatch");
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(x[k] >= x[k - 1])) throw std::invalid_argument(std::string(who) + ": x not sorted");
}

// Solves the 3x3 system A z = b by Gaussian elimination with partial pivoting; false if
// (nearly) singular relative to scale.
bool solve3(double A[3][3], double b[3], double z[3], double scale) {
  for (int c = 0; c < 3; ++c) {
    int p = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[p][c])) p = r;
    if (!(std::fabs(A[p][c]) > 1e-12 * scale)) return false;
    if (p != c) {
      for (int k = 0; k < 3; ++k) std::swap(A[p][k], A[c][k]);
      std::swap(b[p], b[c]);
    }
    for (int r = c + 1; r < 3; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < 3; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = 2; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < 3; ++k) s -= A[r][k] * z[k];
    z[r] = s / A[r][r];
  }
  return true;
}

LocalFit fit_unchecked(Values x, Values y, double xe, double h, Weighting wt) {
  LocalFit f;
  const auto lo = std::lower_bound(x.begin(), x.end(), xe - h);
  const auto hi = std::upper_bound(x.begin(), x.end(), xe + h);
  double s[5] = {0, 0, 0, 0, 0}, t[3] = {0, 0, 0};
  double yref = kNaN;
  std::size_t npos = 0, distinct = 0;
  double last_x = kNaN;
  for (auto it = lo; it != hi; ++it) {
    const std::size_t k = static_cast<std::size_t>(it - x.begin());
    if (!std::isfinite(y[k]) || !std::isfinite(x[k])) continue;
    const double u = (x[k] - xe) / h;
    const double au = std::fabs(u);
    double w;
    if (wt == Weighting::Tricube) {
      if (au >= 1.0) continue;
      const double q = 1.0 - au * au * au;
      w = q * q * q;
    } else {
      if (au > 1.0) continue;
      w = 1.0;
    }
    if (!(w > 0.0)) continue;
    if (!std::isfinite(yref)) yref = y[k];
    const double yy = y[k] - yref;
    const double u2 = u * u;
    s[0] += w;
    s[1] += w * u;
    s[2] += w * u2;
    s[3] += w * u2 * u;
    s[4] += w * u2 * u2;
    t[0] += w * yy;
    t[1] += w * u * yy;
    t[2] += w * u2 * yy;
    ++npos;
    if (!(x[k] == last_x)) ++distinct;
    last_x = x[k];
  }
  f.points = npos;
  if (distinct < 3) return f;
  double A[3][3] = {{s[0], s[1], s[2]}, {s[1], s[2], s[3]}, {s[2], s[3], s[4]}};
  double z[3] = {0, 0, 0};
  if (!solve3(A, t, z, s[0])) return f;
  f.ok = true;
  f.value = yref + z[0];
  f.slope = z[1] / h;
  f.second = 2.0 * z[2] / (h * h);
  return f;
}

// Vertex of the parabola through (x0,y0), (x1,y1), (x2,y2): abscissa and ordinate.  Falls
// back to the middle point if the three are collinear or the vertex leaves [x0, x2].
void parabola_vertex(double x0, double y0, double x1, double y1, double x2, double y2,
                     double& xv, double& yv) {
  const double d0 = (y1 - y0) / (x1 - x0), d1 = (y2 - y1) / (x2 - x1);
  const double a = (d1 - d0) / (x2 - x0);
  xv = x1;
  yv = y1;
  if (!(a != 0.0) || !std::isfinite(a)) return;
  const double b = d0 - a * (x0 + x1);  // y = a x^2 + b x + c
  const double xs = -b / (2.0 * a);
  if (!(xs >= x0 && xs <= x2)) return;
  xv = xs;
  yv = y0 + d0 * (xs - x0) + a * (xs - x0) * (xs - x1);
}

}  // namespace

LocalFit local_quadratic(Values x_m, Values y_m, double xe_m, double half_width_m, Weighting w) {
  check_sorted(x_m, y_m, "local_quadratic");
  if (!(half_width_m > 0.0)) throw std::invalid_argument("local_quadratic: half width <= 0");
  return fit_unchecked(x_m, y_m, xe_m, half_width_m, w);
}

std::vector<double> smooth(Values x_m, Values y_m, Values xe_m, double half_width_m,
                           Weighting w) {
  check_sorted(x_m, y_m, "smooth");
  if (!(half_width_m > 0.0)) throw std::invalid_argument("smooth: half width <= 0");
  std::vector<double> out(xe_m.size());
  for (std::size_t k = 0; k < xe_m.size(); ++k)
    out[k] = fit_unchecked(x_m, y_m, xe_m[k], half_width_m, w).value;
  return out;
}

std::vector<double> slope(Values x_m, Values y_m, Values xe_m, double half_width_m,
                          Weighting w) {
  check_sorted(x_m, y_m, "slope");
  if (!(half_width_m > 0.0)) throw std::invalid_argument("slope: half width <= 0");
  std::vector<double> out(xe_m.size());
  for (std::size_t k = 0; k < xe_m.size(); ++k)
    out[k] = fit_unchecked(x_m, y_m, xe_m[k], half_width_m, w).slope;
  return out;
}

double curvature_1_m(double slope_, double second_1_m) {
  const double q = 1.0 + slope_ * slope_;
  return second_1_m / (q * std::sqrt(q));
}

double radius_of_curvature_m(double slope_, double second_1_m) {
  const double k = std::fabs(curvature_1_m(slope_, second_1_m));
  if (std::isnan(k)) return kNaN;
  return k > 0.0 ? 1.0 / k : kInf;
}

namespace {
// The local fit at each of xe_m; with `skip_missing`, not where y_m[k] (xe_m = x_m) is missing.
CurvatureProfile evaluate(Values x_m, Values y_m, Values xe_m, double half_width_m, Weighting w,
                          bool skip_missing) {
  const std::size_t n = xe_m.size();
  CurvatureProfile c;
  c.x_m.assign(xe_m.begin(), xe_m.end());
  c.y_m.assign(n, kNaN);
  c.slope.assign(n, kNaN);
  c.second_1_m.assign(n, kNaN);
  c.curvature_1_m.assign(n, kNaN);
  c.radius_m.assign(n, kNaN);
  for (std::size_t k = 0; k < n; ++k) {
    if (skip_missing && !std::isfinite(y_m[k])) continue;
    const LocalFit f = fit_unchecked(x_m, y_m, xe_m[k], half_width_m, w);
    if (!f.ok) continue;
    c.y_m[k] = f.value;
    c.slope[k] = f.slope;
    c.second_1_m[k] = f.second;
    c.curvature_1_m[k] = curvature_1_m(f.slope, f.second);
    c.radius_m[k] = radius_of_curvature_m(f.slope, f.second);
  }
  return c;
}
}  // namespace

CurvatureProfile curvature_profile(Values x_m, Values y_m, double half_width_m, Weighting w) {
  check_sorted(x_m, y_m, "curvature_profile");
  if (!(half_width_m > 0.0)) throw std::invalid_argument("curvature_profile: half width <= 0");
  return evaluate(x_m, y_m, x_m, half_width_m, w, true);
}

CurvatureProfile curvature_profile_at(Values x_m, Values y_m, Values xe_m, double half_width_m,
                                      Weighting w) {
  check_sorted(x_m, y_m, "curvature_profile_at");
  if (!(half_width_m > 0.0))
    throw std::invalid_argument("curvature_profile_at: half width <= 0");
  for (std::size_t k = 1; k < xe_m.size(); ++k)
    if (!(xe_m[k] > xe_m[k - 1]))
      throw std::invalid_argument("curvature_profile_at: evaluation points not increasing");
  return evaluate(x_m, y_m, xe_m, half_width_m, w, false);
}

namespace {

struct Extremum {
  std::size_t k;
  double x, y, kappa;
};

// Local extrema of the given sense (sense = +1: maxima of kappa > 0; -1: minima of kappa < 0)
// of the valid curvature samples within [x_min, x_max] and below max_radius.
std::vector<Extremum> extrema(const CurvatureProfile& c, int sense, const HingeOptions& o) {
  // valid data range: a candidate's smoothing window must lie inside it
  double first = kInf, last = -kInf;
  for (std::size_t k = 0; k < c.x_m.size(); ++k)
    if (std::isfinite(c.y_m[k])) {
      first = std::min(first, c.x_m[k]);
      last = std::max(last, c.x_m[k]);
    }
  const double lo = std::max(o.x_min_m, first + o.half_width_m);
  const double hi = std::min(o.x_max_m, last - o.half_width_m);
  std::vector<std::size_t> idx;  // valid samples in the window
  double kmax = 0.0;
  for (std::size_t k = 0; k < c.x_m.size(); ++k)
    if (std::isfinite(c.curvature_1_m[k]) && c.x_m[k] >= lo && c.x_m[k] <= hi) {
      idx.push_back(k);
      kmax = std::max(kmax, std::fabs(c.curvature_1_m[k]));
    }
  std::vector<Extremum> out;
  const double kmin = std::max(o.max_radius_m > 0.0 ? 1.0 / o.max_radius_m : 0.0,  // 1/inf = 0
                               o.min_relative_strength * kmax);
  const std::size_t m = idx.size();
  for (std::size_t q = 0; q < m; ++q) {
    const std::size_t k = idx[q];
    const double v = sense * c.curvature_1_m[k];
    if (!(v > 0.0) || !(v > kmin)) continue;
    // plateaus of equal values: the first sample of the plateau counts
    const double left = q > 0 ? sense * c.curvature_1_m[idx[q - 1]] : -kInf;
    const double right = q + 1 < m ? sense * c.curvature_1_m[idx[q + 1]] : -kInf;
    if (!(v > left && v >= right)) continue;
    Extremum e{k, c.x_m[k], c.y_m[k], c.curvature_1_m[k]};
    if (q > 0 && q + 1 < m) {
      const std::size_t a = idx[q - 1], b = idx[q + 1];
      double xv, kv;
      parabola_vertex(c.x_m[a], c.curvature_1_m[a], c.x_m[k], c.curvature_1_m[k], c.x_m[b],
                      c.curvature_1_m[b], xv, kv);
      double yv;  // smoothed y at the refined x: linear between the neighbouring samples
      if (xv <= c.x_m[k])
        yv = c.y_m[a] + (c.y_m[k] - c.y_m[a]) * (xv - c.x_m[a]) / (c.x_m[k] - c.x_m[a]);
      else
        yv = c.y_m[k] + (c.y_m[b] - c.y_m[k]) * (xv - c.x_m[k]) / (c.x_m[b] - c.x_m[k]);
      e.x = xv;
      e.y = yv;
      e.kappa = kv;
    }
    out.push_back(e);
  }
  return out;
}

Hinge to_hinge(const Extremum& e) {
  Hinge h;
  h.found = true;
  h.x_m = e.x;
  h.y_m = e.y;
  h.curvature_1_m = e.kappa;
  h.radius_m = e.kappa != 0.0 ? 1.0 / std::fabs(e.kappa) : kInf;
  h.index = e.k;
  return h;
}

}  // namespace

HingePair find_hinges(const CurvatureProfile& c, const HingeOptions& o) {
  const int left_sense = o.left_hinge_concave_down ? -1 : +1;
  const std::vector<Extremum> L = extrema(c, left_sense, o);
  const std::vector<Extremum> R = extrema(c, -left_sense, o);
  HingePair p;
  double best = -1.0;
  for (const Extremum& a : L)
    for (const Extremum& b : R) {
      if (!(b.x > a.x) || b.x - a.x < o.min_separation_m) continue;
      const double score = std::fabs(a.kappa) + std::fabs(b.kappa);
      if (score > best) {
        best = score;
        p.hanging_wall = to_hinge(a);
        p.footwall = to_hinge(b);
      }
    }
  if (best >= 0.0) return p;
  // no ordered pair: report the strongest extremum of each sense on its own side
  auto strongest = [](const std::vector<Extremum>& v) {
    const Extremum* s = nullptr;
    for (const Extremum& e : v)
      if (!s || std::fabs(e.kappa) > std::fabs(s->kappa)) s = &e;
    return s;
  };
  if (const Extremum* a = strongest(L)) p.hanging_wall = to_hinge(*a);
  if (const Extremum* b = strongest(R)) p.footwall = to_hinge(*b);
  // with both present but in the wrong order, keep only the stronger one
  if (p.hanging_wall.found && p.footwall.found) {
    if (std::fabs(p.hanging_wall.curvature_1_m) >= std::fabs(p.footwall.curvature_1_m))
      p.footwall = Hinge{};
    else
      p.hanging_wall = Hinge{};
  }
  return p;
}

HingePair find_hinges(Values x_m, Values y_m, const HingeOptions& o) {
  return find_hinges(curvature_profile(x_m, y_m, o.half_width_m, o.weighting), o);
}

HingePair find_hinges(Values x_m, Values y_m, Values xe_m, const HingeOptions& o) {
  return find_hinges(curvature_profile_at(x_m, y_m, xe_m, o.half_width_m, o.weighting), o);
}

}  // namespace scarp::analysis
