#include "engine/world.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "engine/contact_law.h"

namespace scarp {

namespace {

// Reductions are summed per fixed block of this many items, then over blocks in order, so the
// result does not depend on how many threads ran the blocks.
constexpr std::size_t kBlock = 4096;

std::size_t blocks_of(std::size_t n) { return (n + kBlock - 1) / kBlock; }

}  // namespace

int World::nthreads() const {
  return settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
}

std::size_t World::add_ball(double x, double y, double r, const BallMaterial& mat, int tag,
                            long id) {
  if (!(r > 0.0) || !std::isfinite(r)) throw std::invalid_argument("ball radius must be > 0");
  if (!std::isfinite(x) || !std::isfinite(y))
    throw std::invalid_argument("ball position must be finite");
  const double m = mat.density * std::numbers::pi * r * r;  // unit thickness
  x_.push_back(x);
  y_.push_back(y);
  th_.push_back(0);
  vx_.push_back(0);
  vy_.push_back(0);
  w_.push_back(0);
  fx_.push_back(0);
  fy_.push_back(0);
  tq_.push_back(0);
  r_.push_back(r);
  m_.push_back(m);
  inv_m_.push_back(m > 0 ? 1.0 / m : 0.0);
  inv_i_.push_back(m > 0 ? 2.0 / (m * r * r) : 0.0);
  kn_.push_back(mat.kn);
  ks_.push_back(mat.ks);
  mu_.push_back(mat.mu);
  alpha_.push_back(mat.alpha);
  rho_.push_back(mat.density);
  tag_.push_back(tag);
  if (id < 0) id = next_id_;
  next_id_ = std::max(next_id_, id + 1);
  id_.push_back(id);
  xref_.push_back(x);
  yref_.push_back(y);
  lists_dirty_ = true;
  dt_dirty_ = true;
  return x_.size() - 1;
}

std::size_t World::add_wall(const Wall& w) {
  const double len = std::hypot(w.bx - w.ax, w.by - w.ay);
  if (!(len > 0.0) || !std::isfinite(len)) throw std::invalid_argument("wall has zero length");
  walls_.push_back(w);
  wall_disp_.push_back(0);
  if (w.group >= 0 && static_cast<std::size_t>(w.group) >= groups_.size())
    groups_.resize(static_cast<std::size_t>(w.group) + 1);
  lists_dirty_ = true;
  dt_dirty_ = true;
  return walls_.size() - 1;
}

void World::set_group_velocity(int group, double vx, double vy) {
  if (group < 0) throw std::invalid_argument("wall group must be >= 0");
  if (static_cast<std::size_t>(group) >= groups_.size())
    groups_.resize(static_cast<std::size_t>(group) + 1);
  groups_[group].vx = vx;
  groups_[group].vy = vy;
}

void World::set_ball_stiffness(std::size_t i, double kn, double ks) {
  kn_[i] = kn;
  ks_[i] = ks;
  params_dirty_ = true;
  dt_dirty_ = true;
}

void World::set_ball_friction(std::size_t i, double mu) {
  mu_[i] = mu;
  params_dirty_ = true;
}

void World::set_ball_velocity(std::size_t i, double vx, double vy, double w) {
  vx_[i] = vx;
  vy_[i] = vy;
  w_[i] = w;
}

void World::set_ball_damping(std::size_t i, double alpha) { alpha_[i] = alpha; }

void World::set_wall_friction(std::size_t w, double mu) {
  walls_[w].mu = mu;
  params_dirty_ = true;
}

void World::remove_balls(const std::vector<char>& remove) {
  const std::size_t n = size();
  if (remove.size() != n) throw std::invalid_argument("remove mask has the wrong size");
  std::vector<int> map(n, -1);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!remove[i]) map[i] = static_cast<int>(m++);
  auto compact = [&](auto& v) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!remove[i]) v[k++] = v[i];
    v.resize(m);
  };
  compact(x_), compact(y_), compact(th_), compact(vx_), compact(vy_), compact(w_);
  compact(fx_), compact(fy_), compact(tq_), compact(r_), compact(m_), compact(inv_m_);
  compact(inv_i_), compact(kn_), compact(ks_), compact(mu_), compact(alpha_), compact(rho_);
  compact(tag_), compact(id_), compact(xref_), compact(yref_);

  // Keep the history of surviving pairs, renumbered; the map is monotonic, so rows stay ordered.
  std::vector<int> npi, npj;
  std::vector<double> nfs;
  std::vector<std::size_t> nrow(m + 1, 0);
  for (std::size_t k = 0; k < pi_.size(); ++k) {
    const int a = map[pi_[k]], b = map[pj_[k]];
    if (a < 0 || b < 0 || pfs_[k] == 0.0) continue;
    npi.push_back(a);
    npj.push_back(b);
    nfs.push_back(pfs_[k]);
    ++nrow[a + 1];
  }
  for (std::size_t i = 0; i < m; ++i) nrow[i + 1] += nrow[i];
  pi_ = std::move(npi);
  pj_ = std::move(npj);
  pfs_ = std::move(nfs);
  prow_ = std::move(nrow);
  // Ball-wall history, same treatment.
  std::vector<std::size_t> nwrow(m + 1, 0);
  std::vector<int> nww;
  std::vector<double> nwfs;
  if (wrow_.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      if (map[i] < 0) continue;
      for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e) {
        if (wfs_[e] == 0.0) continue;
        nww.push_back(wwall_[e]);
        nwfs.push_back(wfs_[e]);
        ++nwrow[map[i] + 1];
      }
    }
  }
  for (std::size_t i = 0; i < m; ++i) nwrow[i + 1] += nwrow[i];
  wrow_ = std::move(nwrow);
  wwall_ = std::move(nww);
  wfs_ = std::move(nwfs);
  rebuild_lists();  // keeps every pair array consistent with the new numbering
}

// ---------------------------------------------------------------------------------------------
// Neighbour lists: a cell grid of side 2 r_max + skin bins the balls (counting sort, O(N));
// each ball's row holds its candidates j > i within r_i + r_j + skin, sorted by j.  Lists are
// rebuilt only when some ball has moved more than skin/2 (or a ball plus a wall more than
// skin) since the last build.  Shear history moves from the old rows to the new ones by a
// search of the (short) old row of the same ball.
void World::rebuild_lists() {
  const std::size_t n = size();
  const double skin = settings_.skin;
  ++rebuilds_;

  // old lists, kept for the history transfer
  std::vector<int> opj;
  std::vector<double> ofs;
  std::vector<std::size_t> orow;
  opj.swap(pj_);
  ofs.swap(pfs_);
  orow.swap(prow_);
  // balls appended since the last build have empty old rows
  orow.resize(n + 1, orow.empty() ? 0 : orow.back());
  std::vector<int> oww;
  std::vector<double> owfs;
  std::vector<std::size_t> owrow;
  oww.swap(wwall_);
  owfs.swap(wfs_);
  owrow.swap(wrow_);
  owrow.resize(n + 1, owrow.empty() ? 0 : owrow.back());

  std::vector<std::size_t> row(n + 1, 0);
  std::vector<std::size_t> wrow(n + 1, 0);
  std::vector<int> cand_j;
  std::vector<int> cand_w;

  if (n > 0) {
    double xmin = x_[0], xmax = x_[0], ymin = y_[0], ymax = y_[0], rmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      xmin = std::min(xmin, x_[i]);
      xmax = std::max(xmax, x_[i]);
      ymin = std::min(ymin, y_[i]);
      ymax = std::max(ymax, y_[i]);
      rmax = std::max(rmax, r_[i]);
    }
    double h = 2.0 * rmax + skin;
    // Guard the grid size against scattered balls (the run guards report them; the grid must
    // not exhaust memory first).
    const double maxcells = 4.0 * static_cast<double>(n) + 1024.0;
    while (((xmax - xmin) / h + 1.0) * ((ymax - ymin) / h + 1.0) > maxcells) h *= 2.0;
    const auto gx = static_cast<std::size_t>((xmax - xmin) / h) + 1;
    const auto gy = static_cast<std::size_t>((ymax - ymin) / h) + 1;
    std::vector<std::size_t> cell(n);
    std::vector<std::size_t> cstart(gx * gy + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto cx = std::min(gx - 1, static_cast<std::size_t>((x_[i] - xmin) / h));
      const auto cy = std::min(gy - 1, static_cast<std::size_t>((y_[i] - ymin) / h));
      cell[i] = cy * gx + cx;
      ++cstart[cell[i] + 1];
    }
    for (std::size_t c = 0; c < gx * gy; ++c) cstart[c + 1] += cstart[c];
    std::vector<int> items(n);
    {
      std::vector<std::size_t> fill(cstart.begin(), cstart.end() - 1);
      for (std::size_t i = 0; i < n; ++i) items[fill[cell[i]]++] = static_cast<int>(i);
    }

    // Pass 1 counts, pass 2 fills: each row is written by one thread only.
    auto visit = [&](std::size_t i, auto&& emit) {
      const std::size_t c = cell[i];
      const std::size_t cx = c % gx, cy = c / gx;
      const double xi = x_[i], yi = y_[i], ri = r_[i];
      for (std::size_t yy = (cy > 0 ? cy - 1 : 0); yy <= std::min(gy - 1, cy + 1); ++yy)
        for (std::size_t xx = (cx > 0 ? cx - 1 : 0); xx <= std::min(gx - 1, cx + 1); ++xx) {
          const std::size_t cc = yy * gx + xx;
          for (std::size_t e = cstart[cc]; e < cstart[cc + 1]; ++e) {
            const auto j = static_cast<std::size_t>(items[e]);
            if (j <= i) continue;
            const double dx = x_[j] - xi, dy = y_[j] - yi, cut = ri + r_[j] + skin;
            if (dx * dx + dy * dy < cut * cut) emit(j);
          }
        }
    };
    auto near_wall = [&](std::size_t i, std::size_t w) {
      const Wall& wl = walls_[w];
      double cx, cy;
      law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, x_[i], y_[i], cx, cy);
      const double dx = x_[i] - cx, dy = y_[i] - cy, cut = r_[i] + skin;
      return dx * dx + dy * dy < cut * cut;
    };
    const int nt = nthreads();
#pragma omp parallel for schedule(static) num_threads(nt)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t cnt = 0;
      visit(i, [&](std::size_t) { ++cnt; });
      row[i + 1] = cnt;
      std::size_t wc = 0;
      for (std::size_t w = 0; w < walls_.size(); ++w) wc += near_wall(i, w) ? 1 : 0;
      wrow[i + 1] = wc;
    }
    for (std::size_t i = 0; i < n; ++i) {
      row[i + 1] += row[i];
      wrow[i + 1] += wrow[i];
    }
    cand_j.resize(row[n]);
    cand_w.resize(wrow[n]);
#pragma omp parallel for schedule(static) num_threads(nt)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t p = row[i];
      visit(i, [&](std::size_t j) { cand_j[p++] = static_cast<int>(j); });
      std::sort(cand_j.begin() + static_cast<std::ptrdiff_t>(row[i]),
                cand_j.begin() + static_cast<std::ptrdiff_t>(row[i + 1]));
      std::size_t q = wrow[i];
      for (std::size_t w = 0; w < walls_.size(); ++w)
        if (near_wall(i, w)) cand_w[q++] = static_cast<int>(w);
    }
  }

  const std::size_t np = cand_j.size();
  pi_.resize(np);
  pj_ = std::move(cand_j);
  pfs_.assign(np, 0.0);
  prow_ = std::move(row);
  const std::size_t nw = cand_w.size();
  wwall_ = std::move(cand_w);
  wfs_.assign(nw, 0.0);
  wrow_ = std::move(wrow);
  const int nt = nthreads();
#pragma omp parallel for schedule(static) num_threads(nt)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = prow_[i]; k < prow_[i + 1]; ++k) {
      pi_[k] = static_cast<int>(i);
      for (std::size_t e = orow[i]; e < orow[i + 1]; ++e)
        if (opj[e] == pj_[k]) {
          pfs_[k] = ofs[e];
          break;
        }
    }
    for (std::size_t k = wrow_[i]; k < wrow_[i + 1]; ++k)
      for (std::size_t e = owrow[i]; e < owrow[i + 1]; ++e)
        if (oww[e] == wwall_[k]) {
          wfs_[k] = owfs[e];
          break;
        }
    xref_[i] = x_[i];
    yref_[i] = y_[i];
  }
  pfn_.assign(np, 0.0);
  pfx_.assign(np, 0.0);
  pfy_.assign(np, 0.0);
  pt_.assign(2 * np, 0.0);
  wfn_.assign(nw, 0.0);
  wfx_.assign(nw, 0.0);
  wfy_.assign(nw, 0.0);

  // Gather adjacency: every ball's entries in ascending pair index (serial fill keeps order).
  adj_off_.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) {
    ++adj_off_[pi_[k] + 1];
    ++adj_off_[pj_[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) adj_off_[i + 1] += adj_off_[i];
  adj_.resize(2 * np);
  {
    std::vector<std::size_t> fill(adj_off_.begin(), adj_off_.end() - 1);
    for (std::size_t k = 0; k < np; ++k) {
      adj_[fill[pi_[k]]++] = static_cast<std::uint32_t>(2 * k);
      adj_[fill[pj_[k]]++] = static_cast<std::uint32_t>(2 * k + 1);
    }
  }
  if (2 * np > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error("too many contact pairs for 32-bit adjacency");
  max_disp2_ = 0;
  std::fill(wall_disp_.begin(), wall_disp_.end(), 0.0);
  lists_dirty_ = false;
  params_dirty_ = true;
  dt_dirty_ = true;
}

void World::refresh_pair_params() {
  const std::size_t np = pi_.size(), nw = wwall_.size();
  pkn_.resize(np);
  pks_.resize(np);
  pmu_.resize(np);
  wkn_.resize(nw);
  wks_.resize(nw);
  wmu_.resize(nw);
  const int nt = nthreads();
#pragma omp parallel for schedule(static) num_threads(nt)
  for (std::size_t k = 0; k < np; ++k) {
    const int i = pi_[k], j = pj_[k];
    pkn_[k] = law::series(kn_[i], kn_[j]);
    pks_[k] = law::series(ks_[i], ks_[j]);
    pmu_[k] = law::pair_friction(mu_[i], mu_[j]);
  }
  const std::size_t n = size();
#pragma omp parallel for schedule(static) num_threads(nt)
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e) {
      const Wall& wl = walls_[wwall_[e]];
      wkn_[e] = law::series(kn_[i], wl.kn);
      wks_[e] = law::series(ks_[i], wl.ks);
      wmu_[e] = law::pair_friction(mu_[i], wl.mu);
    }
  params_dirty_ = false;
}

void World::ensure_lists() {
  if (!lists_dirty_) {
    double wmax = 0;
    for (double d : wall_disp_) wmax = std::max(wmax, d);
    const double dmax = std::sqrt(max_disp2_);
    if (2.0 * dmax > settings_.skin || dmax + wmax > settings_.skin) lists_dirty_ = true;
  }
  if (lists_dirty_) rebuild_lists();
  if (params_dirty_) refresh_pair_params();
}

// Automatic step (PFC): per ball, sqrt(m / k_tran) and sqrt(I / k_rot) with the summed
// stiffness of its touching contacts (a ball with none uses its own kn, ks), the minimum over
// balls, times the safety factor.  min is exact, so this is thread-count independent.
void World::refresh_dt() {
  ensure_lists();
  const std::size_t n = size();
  double dtmin = std::numeric_limits<double>::infinity();
  const int nt = nthreads();
#pragma omp parallel for schedule(static) num_threads(nt) reduction(min : dtmin)
  for (std::size_t i = 0; i < n; ++i) {
    if (inv_m_[i] == 0.0) continue;
    double kt = 0, kr = 0;
    // touching is decided from the geometry, so the step is right just after a rebuild too
    for (std::size_t e = adj_off_[i]; e < adj_off_[i + 1]; ++e) {
      const std::size_t k = adj_[e] >> 1;
      const int a = pi_[k], b = pj_[k];
      const double dx = x_[b] - x_[a], dy = y_[b] - y_[a], rs = r_[a] + r_[b];
      if (dx * dx + dy * dy < rs * rs) {
        kt += pkn_[k];
        kr += pks_[k];
      }
    }
    for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e) {
      const Wall& wl = walls_[wwall_[e]];
      double cx, cy;
      law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, x_[i], y_[i], cx, cy);
      const double dx = x_[i] - cx, dy = y_[i] - cy;
      if (dx * dx + dy * dy < r_[i] * r_[i]) {
        kt += wkn_[e];
        kr += wks_[e];
      }
    }
    if (kt == 0.0) {
      kt = kn_[i];
      kr = ks_[i];
    }
    const double m = m_[i];
    const double inertia = 1.0 / inv_i_[i];
    const double d1 = law::critical_step(m, kt);
    const double d2 = law::critical_step(inertia, kr * r_[i] * r_[i]);
    dtmin = std::min(dtmin, std::min(d1, d2));
  }
  dt_ = std::isfinite(dtmin) ? settings_.dt_safety * dtmin : 1e-6;
  dt_dirty_ = false;
  dt_age_ = 0;
}

double World::dt() {
  if (settings_.fixed_dt > 0) return settings_.fixed_dt;
  if (dt_dirty_ || dt_age_ >= settings_.dt_refresh_steps) refresh_dt();
  return dt_;
}

// ---------------------------------------------------------------------------------------------
// One PFC cycle: contact forces from x(t) and v(t - dt/2), then the law of motion.
void World::step(long nsteps) {
  const int nt = nthreads();
  for (long s = 0; s < nsteps; ++s) {
    ensure_lists();
    const double h = dt();
    const std::size_t n = size();
    const std::size_t np = pi_.size();
    const double gy = -settings_.g_level * settings_.g0;

    double maxd2 = 0;
#pragma omp parallel num_threads(nt)
    {
      // --- pair loop: each pair writes only its own slots ---
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < np; ++k) {
        const int i = pi_[k], j = pj_[k];
        const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
        const double rsum = r_[i] + r_[j];
        const double d2 = dx * dx + dy * dy;
        if (d2 >= rsum * rsum || d2 == 0.0) {
          pfs_[k] = 0.0;
          pfn_[k] = 0.0;
          pfx_[k] = 0.0;
          pfy_[k] = 0.0;
          pt_[2 * k] = 0.0;
          pt_[2 * k + 1] = 0.0;
          continue;
        }
        const double d = std::sqrt(d2);
        const double nx = dx / d, ny = dy / d;
        const double ov = rsum - d;
        const double ai = r_[i] - 0.5 * ov, aj = r_[j] - 0.5 * ov;
        const double fn = law::normal_force(pkn_[k], ov);
        // tangential relative velocity of j's contact point with respect to i's, along t
        const double vt = (vx_[j] - vx_[i]) * -ny + (vy_[j] - vy_[i]) * nx - w_[j] * aj -
                          w_[i] * ai;
        const double fs = law::shear_force(pfs_[k], pks_[k], vt * h, pmu_[k], fn);
        pfs_[k] = fs;
        pfn_[k] = fn;
        pfx_[k] = fn * nx - fs * ny;
        pfy_[k] = fn * ny + fs * nx;
        pt_[2 * k] = -ai * fs;
        pt_[2 * k + 1] = -aj * fs;
      }

      // --- ball loop: gather in ascending pair order, walls, gravity, damping, motion ---
#pragma omp for schedule(static) reduction(max : maxd2)
      for (std::size_t i = 0; i < n; ++i) {
        double fx = 0, fy = 0, tq = 0;
        for (std::size_t e = adj_off_[i]; e < adj_off_[i + 1]; ++e) {
          const std::uint32_t a = adj_[e];
          const std::size_t k = a >> 1;
          const double sg = (a & 1u) ? 1.0 : -1.0;
          fx += sg * pfx_[k];
          fy += sg * pfy_[k];
          tq += pt_[a];
        }
        for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e) {
          const Wall& wl = walls_[wwall_[e]];
          double cx, cy;
          law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, x_[i], y_[i], cx, cy);
          const double dx = x_[i] - cx, dy = y_[i] - cy, d2 = dx * dx + dy * dy;
          if (d2 >= r_[i] * r_[i] || d2 == 0.0) {
            wfs_[e] = wfn_[e] = wfx_[e] = wfy_[e] = 0.0;
            continue;
          }
          const double d = std::sqrt(d2);
          const double nx = dx / d, ny = dy / d;
          const double ov = r_[i] - d;
          const double a = r_[i] - 0.5 * ov;
          double wvx = 0, wvy = 0;
          if (wl.group >= 0) {
            wvx = groups_[wl.group].vx;
            wvy = groups_[wl.group].vy;
          }
          const double fn = law::normal_force(wkn_[e], ov);
          const double vt = (vx_[i] - wvx) * -ny + (vy_[i] - wvy) * nx - w_[i] * a;
          const double fs = law::shear_force(wfs_[e], wks_[e], vt * h, wmu_[e], fn);
          const double bx = fn * nx - fs * ny, by = fn * ny + fs * nx;
          wfs_[e] = fs;
          wfn_[e] = fn;
          wfx_[e] = bx;
          wfy_[e] = by;
          fx += bx;
          fy += by;
          tq += -a * fs;
        }
        fy += m_[i] * gy;
        fx_[i] = fx;
        fy_[i] = fy;
        tq_[i] = tq;
        const double al = alpha_[i];
        vx_[i] += law::locally_damped(fx, vx_[i], al) * inv_m_[i] * h;
        vy_[i] += law::locally_damped(fy, vy_[i], al) * inv_m_[i] * h;
        w_[i] += law::locally_damped(tq, w_[i], al) * inv_i_[i] * h;
        x_[i] += vx_[i] * h;
        y_[i] += vy_[i] * h;
        th_[i] += w_[i] * h;
        const double ex = x_[i] - xref_[i], ey = y_[i] - yref_[i];
        maxd2 = std::max(maxd2, ex * ex + ey * ey);
      }
    }
    max_disp2_ = maxd2;

    // rigid wall groups translate with their prescribed velocity
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      Wall& wl = walls_[w];
      if (wl.group < 0) continue;
      const Group& g = groups_[wl.group];
      const double ddx = g.vx * h, ddy = g.vy * h;
      wl.ax += ddx;
      wl.ay += ddy;
      wl.bx += ddx;
      wl.by += ddy;
      wall_disp_[w] += std::hypot(ddx, ddy);
    }
    for (Group& g : groups_) {
      g.dx += g.vx * h;
      g.dy += g.vy * h;
    }
    time_ += h;
    ++steps_;
    ++dt_age_;
  }
}

// ---------------------------------------------------------------------------------------------
void World::group_reaction(int group, double& fx, double& fy) const {
  fx = fy = 0;
  const std::size_t n = size();
  if (wrow_.size() != n + 1) return;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e)
      if (walls_[wwall_[e]].group == group) {
        fx -= wfx_[e];
        fy -= wfy_[e];
      }
}

void World::group_displacement(int group, double& dx, double& dy) const {
  dx = dy = 0;
  if (group >= 0 && static_cast<std::size_t>(group) < groups_.size()) {
    dx = groups_[group].dx;
    dy = groups_[group].dy;
  }
}

Diagnostics World::diagnostics() const {
  Diagnostics d;
  const std::size_t n = size();
  d.balls = n;
  // per-block partial sums, combined in block order
  const std::size_t nb = blocks_of(n);
  std::vector<double> unb(nb, 0.0), ke(nb, 0.0);
  std::vector<std::size_t> nfree(nb, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      if (inv_m_[i] == 0.0) continue;
      unb[b] += std::hypot(fx_[i], fy_[i]);
      ke[b] += 0.5 * m_[i] * (vx_[i] * vx_[i] + vy_[i] * vy_[i]) + 0.5 * w_[i] * w_[i] / inv_i_[i];
      ++nfree[b];
    }
  }
  double sunb = 0, ske = 0;
  std::size_t free_balls = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    sunb += unb[b];
    ske += ke[b];
    free_balls += nfree[b];
  }
  double sf = 0, sf2 = 0, fmax = 0;
  std::size_t cbb = 0, cbw = 0;
  for (std::size_t k = 0; k < pfn_.size(); ++k)
    if (pfn_[k] > 0.0) {
      const double f = std::hypot(pfn_[k], pfs_[k]);
      sf += f;
      sf2 += f * f;
      fmax = std::max(fmax, f);
      ++cbb;
    }
  for (std::size_t e = 0; e < wfn_.size(); ++e)
    if (wfn_[e] > 0.0) {
      const double f = std::hypot(wfn_[e], wfs_[e]);
      sf += f;
      sf2 += f * f;
      fmax = std::max(fmax, f);
      ++cbw;
    }
  const std::size_t nc = cbb + cbw;
  d.contacts_ball_ball = cbb;
  d.contacts_ball_wall = cbw;
  d.kinetic_energy_J = ske;
  d.mean_unbalanced_N = free_balls ? sunb / static_cast<double>(free_balls) : 0.0;
  d.mean_contact_force_N = nc ? sf / static_cast<double>(nc) : 0.0;
  d.max_contact_force_N = fmax;
  d.std_contact_force_N =
      nc ? std::sqrt(std::max(0.0, sf2 / static_cast<double>(nc) -
                                       d.mean_contact_force_N * d.mean_contact_force_N))
         : 0.0;
  // No contacts at all: the ratio is undefined; report 1 (far from equilibrium) unless
  // nothing moves or pushes.
  d.unbalanced_ratio = d.mean_contact_force_N > 0.0
                           ? d.mean_unbalanced_N / d.mean_contact_force_N
                           : (d.mean_unbalanced_N > 0.0 ? 1.0 : 0.0);
  d.coordination = free_balls ? static_cast<double>(2 * cbb + cbw) / static_cast<double>(free_balls)
                              : 0.0;
  return d;
}

std::vector<ContactRecord> World::contacts() const {
  std::vector<ContactRecord> out;
  for (std::size_t k = 0; k < pfn_.size(); ++k) {
    if (!(pfn_[k] > 0.0)) continue;
    const int i = pi_[k], j = pj_[k];
    ContactRecord c;
    c.i = i;
    c.j = j;
    c.lx = x_[j] - x_[i];
    c.ly = y_[j] - y_[i];
    const double d = std::hypot(c.lx, c.ly);
    c.nx = c.lx / d;
    c.ny = c.ly / d;
    const double ov = r_[i] + r_[j] - d;
    const double ai = r_[i] - 0.5 * ov;
    c.cx = x_[i] + ai * c.nx;
    c.cy = y_[i] + ai * c.ny;
    c.fn = pfn_[k];
    c.fs = pfs_[k];
    out.push_back(c);
  }
  const std::size_t n = size();
  for (std::size_t i = 0; i < n && wrow_.size() == n + 1; ++i)
    for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e) {
      if (!(wfn_[e] > 0.0)) continue;
      const Wall& wl = walls_[wwall_[e]];
      double cx, cy;
      law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, x_[i], y_[i], cx, cy);
      ContactRecord c;
      c.i = static_cast<int>(i);
      c.j = -wwall_[e] - 1;
      const double dx = x_[i] - cx, dy = y_[i] - cy, d = std::hypot(dx, dy);
      c.nx = dx / d;
      c.ny = dy / d;
      c.cx = cx;
      c.cy = cy;
      c.lx = cx - x_[i];  // from the ball centre to the contact point
      c.ly = cy - y_[i];
      c.fn = wfn_[e];
      c.fs = wfs_[e];
      out.push_back(c);
    }
  return out;
}

namespace {
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    bytes(v.data(), v.size() * sizeof(T));
  }
};

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::ostream& o, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  put(o, n);
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void get(std::istream& in, T& v) {
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!in) throw std::runtime_error("world state is truncated");
}
template <class T>
void get_vec(std::istream& in, std::vector<T>& v, std::uint64_t limit) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > limit) throw std::runtime_error("world state has an implausible array length");
  v.resize(n);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw std::runtime_error("world state is truncated");
}
}  // namespace

std::uint64_t World::state_hash() const {
  Fnv f;
  f.vec(x_), f.vec(y_), f.vec(th_), f.vec(vx_), f.vec(vy_), f.vec(w_);
  f.vec(pfs_), f.vec(wfs_);
  for (const Wall& w : walls_) f.bytes(&w, sizeof(Wall));
  f.bytes(&time_, sizeof time_);
  return f.h;
}

void World::save_state(std::ostream& o) const {
  const std::uint32_t magic = 0x53435257;  // "SCRW"
  put(o, magic);
  put(o, settings_);
  put(o, time_), put(o, steps_), put(o, rebuilds_), put(o, next_id_), put(o, dt_);
  put(o, dt_age_), put(o, max_disp2_);
  const std::uint8_t flags = static_cast<std::uint8_t>((dt_dirty_ ? 1 : 0) | (lists_dirty_ ? 2 : 0));
  put(o, flags);
  put_vec(o, x_), put_vec(o, y_), put_vec(o, th_), put_vec(o, vx_), put_vec(o, vy_);
  put_vec(o, w_), put_vec(o, fx_), put_vec(o, fy_), put_vec(o, tq_), put_vec(o, r_);
  put_vec(o, m_), put_vec(o, inv_m_), put_vec(o, inv_i_), put_vec(o, kn_), put_vec(o, ks_);
  put_vec(o, mu_), put_vec(o, alpha_), put_vec(o, rho_), put_vec(o, tag_), put_vec(o, id_);
  put_vec(o, xref_), put_vec(o, yref_), put_vec(o, wall_disp_);
  put_vec(o, pj_), put_vec(o, prow_), put_vec(o, pfs_), put_vec(o, pfn_);
  put_vec(o, wrow_), put_vec(o, wwall_), put_vec(o, wfs_), put_vec(o, wfn_);
  put_vec(o, walls_);
  put_vec(o, groups_);
}

void World::load_state(std::istream& in) {
  std::uint32_t magic = 0;
  get(in, magic);
  if (magic != 0x53435257) throw std::runtime_error("not a scarp world state");
  World w;
  get(in, w.settings_);
  get(in, w.time_), get(in, w.steps_), get(in, w.rebuilds_), get(in, w.next_id_), get(in, w.dt_);
  get(in, w.dt_age_), get(in, w.max_disp2_);
  std::uint8_t flags = 0;
  get(in, flags);
  const std::uint64_t L = 1ull << 32;
  get_vec(in, w.x_, L), get_vec(in, w.y_, L), get_vec(in, w.th_, L), get_vec(in, w.vx_, L);
  get_vec(in, w.vy_, L), get_vec(in, w.w_, L), get_vec(in, w.fx_, L), get_vec(in, w.fy_, L);
  get_vec(in, w.tq_, L), get_vec(in, w.r_, L), get_vec(in, w.m_, L), get_vec(in, w.inv_m_, L);
  get_vec(in, w.inv_i_, L), get_vec(in, w.kn_, L), get_vec(in, w.ks_, L), get_vec(in, w.mu_, L);
  get_vec(in, w.alpha_, L), get_vec(in, w.rho_, L), get_vec(in, w.tag_, L), get_vec(in, w.id_, L);
  get_vec(in, w.xref_, L), get_vec(in, w.yref_, L), get_vec(in, w.wall_disp_, L);
  get_vec(in, w.pj_, L), get_vec(in, w.prow_, L), get_vec(in, w.pfs_, L), get_vec(in, w.pfn_, L);
  get_vec(in, w.wrow_, L), get_vec(in, w.wwall_, L), get_vec(in, w.wfs_, L), get_vec(in, w.wfn_, L);
  get_vec(in, w.walls_, L);
  get_vec(in, w.groups_, L);
  const std::size_t n = w.x_.size();
  const auto same = [n](const auto& v) { return v.size() == n; };
  if (!(same(w.y_) && same(w.th_) && same(w.vx_) && same(w.vy_) && same(w.w_) && same(w.fx_) &&
        same(w.fy_) && same(w.tq_) && same(w.r_) && same(w.m_) && same(w.inv_m_) &&
        same(w.inv_i_) && same(w.kn_) && same(w.ks_) && same(w.mu_) && same(w.alpha_) &&
        same(w.rho_) && same(w.tag_) && same(w.id_) && same(w.xref_) && same(w.yref_)) ||
      w.prow_.size() != n + 1 || w.wrow_.size() != n + 1 || w.prow_.back() != w.pj_.size() ||
      w.pfs_.size() != w.pj_.size() || w.pfn_.size() != w.pj_.size() ||
      w.wrow_.back() != w.wwall_.size() || w.wfs_.size() != w.wwall_.size() ||
      w.wfn_.size() != w.wwall_.size() || w.wall_disp_.size() != w.walls_.size())
    throw std::runtime_error("world state arrays are inconsistent");
  for (std::size_t i = 0; i < n; ++i)
    if (w.prow_[i] > w.prow_[i + 1] || w.wrow_[i] > w.wrow_[i + 1])
      throw std::runtime_error("world state arrays are inconsistent");
  for (int j : w.pj_)
    if (j < 0 || static_cast<std::size_t>(j) >= n)
      throw std::runtime_error("world state has a bad pair index");
  for (int ww : w.wwall_)
    if (ww < 0 || static_cast<std::size_t>(ww) >= w.walls_.size())
      throw std::runtime_error("world state has a bad wall index");
  for (const Wall& wl : w.walls_)
    if (wl.group >= 0 && static_cast<std::size_t>(wl.group) >= w.groups_.size())
      throw std::runtime_error("world state has a bad wall group");
  // Rebuild the derived arrays (pair first-ball index, adjacency, parameters) exactly as the
  // writer had them: they are functions of the saved rows.
  const std::size_t np = w.pj_.size();
  w.pi_.resize(np);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = w.prow_[i]; k < w.prow_[i + 1]; ++k) w.pi_[k] = static_cast<int>(i);
  w.adj_off_.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) {
    ++w.adj_off_[w.pi_[k] + 1];
    ++w.adj_off_[w.pj_[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) w.adj_off_[i + 1] += w.adj_off_[i];
  w.adj_.resize(2 * np);
  {
    std::vector<std::size_t> fill(w.adj_off_.begin(), w.adj_off_.end() - 1);
    for (std::size_t k = 0; k < np; ++k) {
      w.adj_[fill[w.pi_[k]]++] = static_cast<std::uint32_t>(2 * k);
      w.adj_[fill[w.pj_[k]]++] = static_cast<std::uint32_t>(2 * k + 1);
    }
  }
  w.pfx_.assign(np, 0.0);
  w.pfy_.assign(np, 0.0);
  w.pt_.assign(2 * np, 0.0);
  const std::size_t nw = w.wwall_.size();
  w.wfx_.assign(nw, 0.0);
  w.wfy_.assign(nw, 0.0);
  w.dt_dirty_ = flags & 1;
  w.lists_dirty_ = flags & 2;
  w.params_dirty_ = true;
  *this = std::move(w);
}

}  // namespace scarp
