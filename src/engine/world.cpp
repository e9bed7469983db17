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


// Small worlds run on one thread (Settings::serial_below): there the barriers cost more than
// the work.  More threads than index ranges would have nothing to do.  Results do not depend
// on the thread count, so this changes only the speed.
int World::nthreads() const {
  if (x_.size() < settings_.serial_below) return 1;
  const int want = settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
  return std::clamp(want, 1, static_cast<int>(kPartitions));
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
  hot_dirty_ = true;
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
  if (i < hot_.size()) hot_[i].kn = kn, hot_[i].ks = ks;  // (else refresh_hot fills them)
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
  hot_dirty_ = true;
}

void World::refresh_hot() {
  const std::size_t n = size();
  hot_.resize(n);
  acc_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    hot_[i] = kernel::Hot{x_[i], y_[i], vx_[i], vy_[i], w_[i], r_[i], kn_[i], ks_[i]};
    acc_[i] = kernel::Acc{0.0, 0.0, 0.0, 0.0};
  }
  hot_dirty_ = false;
}

void World::set_ball_damping(std::size_t i, double alpha) { alpha_[i] = alpha; }

void World::set_ball_density(std::size_t i, double rho) {
  if (!(rho > 0.0) || !std::isfinite(rho)) throw std::invalid_argument("ball density must be > 0");
  const double m = rho * std::numbers::pi * r_[i] * r_[i];
  rho_[i] = rho;
  m_[i] = m;
  inv_m_[i] = 1.0 / m;
  inv_i_[i] = 2.0 / (m * r_[i] * r_[i]);
  dt_dirty_ = true;
}

void World::set_wall_friction(std::size_t w, double mu) { walls_[w].mu = mu; }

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
  hot_dirty_ = true;

  // Keep the shear history of surviving pairs, renumbered, as one row per ball (internal and
  // cross merged); the rebuild below looks history up by (i, j) in these rows.
  std::vector<int> npj;
  std::vector<double> nfs;
  std::vector<std::size_t> nrow(m + 1, 0);
  if (prow_.size() == n + 1 && crow_.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      if (map[i] < 0) continue;
      for (std::size_t k = prow_[i]; k < prow_[i + 1]; ++k)
        if (map[pj_[k]] >= 0 && pfs_[k] != 0.0) {
          npj.push_back(map[pj_[k]]);
          nfs.push_back(pfs_[k]);
          ++nrow[map[i] + 1];
        }
      for (std::size_t k = crow_[i]; k < crow_[i + 1]; ++k)
        if (map[cj_[k]] >= 0 && cfs_[k] != 0.0) {
          npj.push_back(map[cj_[k]]);
          nfs.push_back(cfs_[k]);
          ++nrow[map[i] + 1];
        }
    }
  }
  for (std::size_t i = 0; i < m; ++i) nrow[i + 1] += nrow[i];
  pj_ = std::move(npj);
  pfs_ = std::move(nfs);
  prow_ = std::move(nrow);
  crow_.assign(m + 1, 0);
  ci_.clear(), cj_.clear(), cfs_.clear();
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
// each ball's row holds its candidates j > i within r_i + r_j + skin, sorted by j, split into
// internal and cross pairs (see world.h).  Lists are rebuilt only when some ball has moved more
// than skin/2 (or a ball plus a wall more than skin) since the last build.  Shear history moves
// from the old rows to the new ones by a search of the (short) old rows of the same ball.
namespace {

template <class T>
std::vector<T> take(std::vector<T>& v) {
  std::vector<T> out;
  out.swap(v);
  return out;
}

}  // namespace

void World::rebuild_lists() {
  const std::size_t n = size();
  const double skin = settings_.skin;
  ++rebuilds_;

  // old lists, kept for the history transfer (rows of balls appended since are empty)
  auto grow = [n](std::vector<std::size_t>& row) { row.resize(n + 1, row.empty() ? 0 : row.back()); };
  std::vector<int> opj = take(pj_), ocj = take(cj_), oww = take(wwall_);
  std::vector<double> ofs = take(pfs_), ocfs = take(cfs_), owfs = take(wfs_);
  std::vector<std::size_t> oprow = take(prow_), ocrow = take(crow_), owrow = take(wrow_);
  grow(oprow), grow(ocrow), grow(owrow);

  part_.resize(kPartitions + 1);
  for (std::size_t p = 0; p <= kPartitions; ++p) part_[p] = p * n / kPartitions;
  auto part_of = [&](std::size_t i) {
    std::size_t p = i * kPartitions / (n > 0 ? n : 1);
    while (p > 0 && part_[p] > i) --p;
    while (part_[p + 1] <= i) ++p;
    return p;
  };

  std::vector<std::size_t> row(n + 1, 0), wrow(n + 1, 0);
  std::vector<int> cand;
  std::vector<int> cand_w;
  const int nt = nthreads();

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
    // Pass 1 counts, pass 2 fills: each row is written by one thread only.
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
    cand.resize(row[n]);
    cand_w.resize(wrow[n]);
#pragma omp parallel for schedule(static) num_threads(nt)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t p = row[i];
      visit(i, [&](std::size_t j) { cand[p++] = static_cast<int>(j); });
      std::sort(cand.begin() + static_cast<std::ptrdiff_t>(row[i]),
                cand.begin() + static_cast<std::ptrdiff_t>(row[i + 1]));
      std::size_t q = wrow[i];
      for (std::size_t w = 0; w < walls_.size(); ++w)
        if (near_wall(i, w)) cand_w[q++] = static_cast<int>(w);
    }
  }

  // split rows into internal and cross pairs
  prow_.assign(n + 1, 0);
  crow_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t end = part_[part_of(i) + 1];
    std::size_t internal = 0;
    for (std::size_t e = row[i]; e < row[i + 1]; ++e) internal += static_cast<std::size_t>(cand[e]) < end;
    prow_[i + 1] = prow_[i] + internal;
    crow_[i + 1] = crow_[i] + (row[i + 1] - row[i] - internal);
  }
  pi_.resize(prow_[n]);
  pj_.resize(prow_[n]);
  pfs_.assign(prow_[n], 0.0);
  pfn_.assign(prow_[n], 0.0);
  pnx_.assign(prow_[n], 0.0);
  pny_.assign(prow_[n], 0.0);
  cj_.resize(crow_[n]);
  ci_.resize(crow_[n]);
  cfs_.assign(crow_[n], 0.0);
  wrow_ = std::move(wrow);
  wwall_ = std::move(cand_w);
  wfs_.assign(wwall_.size(), 0.0);

  auto old_history = [&](std::size_t i, int j) {
    for (std::size_t e = oprow[i]; e < oprow[i + 1]; ++e)
      if (opj[e] == j) return ofs[e];
    for (std::size_t e = ocrow[i]; e < ocrow[i + 1]; ++e)
      if (ocj[e] == j) return ocfs[e];
    return 0.0;
  };
#pragma omp parallel for schedule(static) num_threads(nt)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t end = part_[part_of(i) + 1];
    std::size_t p = prow_[i], c = crow_[i];
    for (std::size_t e = row[i]; e < row[i + 1]; ++e) {
      const int j = cand[e];
      if (static_cast<std::size_t>(j) < end) {
        pi_[p] = static_cast<int>(i);
        pj_[p] = j;
        pfs_[p++] = old_history(i, j);
      } else {
        cj_[c] = j;
        ci_[c] = static_cast<int>(i);
        cfs_[c++] = old_history(i, j);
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
  reset_cross_outputs();
  wfn_.assign(wwall_.size(), 0.0);
  wfx_.assign(wwall_.size(), 0.0);
  wfy_.assign(wwall_.size(), 0.0);
  max_disp2_ = 0;
  std::fill(wall_disp_.begin(), wall_disp_.end(), 0.0);
  lists_dirty_ = false;
  params_dirty_ = true;
  dt_dirty_ = true;
}

// The per-step outputs of the cross pairs, and the j side's copy of their shear history.
void World::reset_cross_outputs() {
  const std::size_t nc = cj_.size();
  if (nc > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error("too many cross pairs for 32-bit lane lists");
  cfs_j_ = cfs_;
  cfn_.assign(nc, 0.0);
  cnx_.assign(nc, 0.0);
  cny_.assign(nc, 0.0);
  lanes_ = 0;
}

World::LaneRange World::lane_range(int lane, int lanes) const {
  const auto L = static_cast<std::size_t>(lane), T = static_cast<std::size_t>(lanes);
  const std::size_t p0 = L * kPartitions / T, p1 = (L + 1) * kPartitions / T;
  return {part_[p0], part_[p1], p0, p1};
}

void World::ensure_lanes(int lanes) {
  if (lanes_ == lanes) return;
  const std::size_t n = size(), nc = cj_.size();
  const auto T = static_cast<std::size_t>(lanes);
  std::vector<std::size_t> first(T + 1);  // first ball of each lane
  for (std::size_t L = 0; L <= T; ++L) first[L] = part_[L * kPartitions / T];
  auto lane_of = [&](std::size_t b) {
    return static_cast<std::size_t>(std::upper_bound(first.begin(), first.end() - 1, b) - first.begin()) - 1;
  };
  lane_cross_.assign(T, {});
  lane_export_.assign(T, {});
  std::vector<char> exported(n, 0);
  for (std::size_t k = 0; k < nc; ++k) {
    const auto i = static_cast<std::size_t>(ci_[k]), j = static_cast<std::size_t>(cj_[k]);
    const std::size_t li = lane_of(i), lj = lane_of(j);
    lane_cross_[li].push_back(static_cast<std::uint32_t>(k));
    if (lj != li) {
      lane_cross_[lj].push_back(static_cast<std::uint32_t>(k));
      exported[i] = exported[j] = 1;
    }
  }
  halo_slot_.assign(n, -1);
  halo_n_ = 0;
  for (std::size_t b = 0; b < n; ++b)
    if (exported[b]) {
      halo_slot_[b] = static_cast<int>(halo_n_++);
      lane_export_[lane_of(b)].push_back(static_cast<std::uint32_t>(b));
    }
  halo_.resize(2 * halo_n_);
  lanes_ = lanes;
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

// The friction (the smaller) of every candidate pair, cached because it changes only when the
// balls' does.  (The contact stiffness is computed in the kernel from the hot records.)
void World::refresh_pair_params() {
  const std::size_t n = size();
  pmu_.resize(pj_.size());
  cmu_.resize(cj_.size());
  const int nt = nthreads();
#pragma omp parallel num_threads(nt)
  {
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = prow_[i]; k < prow_[i + 1]; ++k)
        pmu_[k] = law::pair_friction(mu_[i], mu_[pj_[k]]);
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < cj_.size(); ++k) cmu_[k] = law::pair_friction(mu_[ci_[k]], mu_[cj_[k]]);
  }
  params_dirty_ = false;
}

// Calls f(i, j, nx, ny, fn, fs) for every ball-ball pair that touched at the last step, with
// the normal and forces that step used (internal pairs, then cross pairs).
template <class F>
void World::for_each_touching_pair(F&& f) const {
  const std::size_t n = size();
  if (prow_.size() != n + 1 || crow_.size() != n + 1 || pfn_.size() != pj_.size() ||
      cfn_.size() != cj_.size())
    return;
  for (std::size_t k = 0; k < pj_.size(); ++k)
    if (pfn_[k] > 0.0)
      f(static_cast<std::size_t>(pi_[k]), static_cast<std::size_t>(pj_[k]), pnx_[k], pny_[k], pfn_[k],
        pfs_[k]);
  for (std::size_t k = 0; k < cj_.size(); ++k)
    if (cfn_[k] > 0.0)
      f(static_cast<std::size_t>(ci_[k]), static_cast<std::size_t>(cj_[k]), cnx_[k], cny_[k], cfn_[k],
        cfs_[k]);
}

// Automatic step (PFC): per ball, sqrt(m / k_tran) and sqrt(I / k_rot) with the summed
// stiffness of its touching contacts (a ball with none uses its own kn, ks), the minimum over
// balls, times the safety factor.  Touching is decided from the geometry, so the step is right
// just after a rebuild too.  Each lane sums its balls' stiffnesses in the canonical order
// (internal pairs, then cross pairs, ascending) and the lanes' minima are combined with min,
// which is exact: the step does not depend on the lane or thread count.
double World::lane_dt_min(int lane, int lanes, const Wall* walls) {
  const LaneRange lr = lane_range(lane, lanes);
  double* __restrict KT = kt_.data();
  double* __restrict KR = kr_.data();
  for (std::size_t i = lr.b0; i < lr.b1; ++i) KT[i] = KR[i] = 0.0;
  auto touching = [&](std::size_t i, std::size_t j, bool own_i, bool own_j) {
    const double dx = x_[j] - x_[i], dy = y_[j] - y_[i], rs = r_[i] + r_[j];
    if (dx * dx + dy * dy >= rs * rs) return;
    const double kn = law::series(kn_[i], kn_[j]), ks = law::series(ks_[i], ks_[j]);
    if (own_i) KT[i] += kn, KR[i] += ks;
    if (own_j) KT[j] += kn, KR[j] += ks;
  };
  for (std::size_t k = prow_[lr.b0]; k < prow_[lr.b1]; ++k) touching(pi_[k], pj_[k], true, true);
  for (const std::uint32_t k : lane_cross_[lane]) {
    const auto i = static_cast<std::size_t>(ci_[k]), j = static_cast<std::size_t>(cj_[k]);
    touching(i, j, i >= lr.b0 && i < lr.b1, j >= lr.b0 && j < lr.b1);
  }
  double dtmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = lr.b0; i < lr.b1; ++i) {
    if (inv_m_[i] == 0.0) continue;
    for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e) {
      const Wall& wl = walls[wwall_[e]];
      double cx, cy;
      law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, x_[i], y_[i], cx, cy);
      const double dx = x_[i] - cx, dy = y_[i] - cy;
      if (dx * dx + dy * dy < r_[i] * r_[i]) {
        KT[i] += law::series(kn_[i], wl.kn);
        KR[i] += law::series(ks_[i], wl.ks);
      }
    }
    if (KT[i] == 0.0) {
      KT[i] = kn_[i];
      KR[i] = ks_[i];
    }
    const double d1 = law::critical_step(m_[i], KT[i]);
    const double d2 = law::critical_step(1.0 / inv_i_[i], KR[i] * r_[i] * r_[i]);
    dtmin = std::min(dtmin, std::min(d1, d2));
  }
  return dtmin;
}

namespace {
double safe_dt(double safety, double dtmin) { return std::isfinite(dtmin) ? safety * dtmin : 1e-6; }
}  // namespace

void World::refresh_dt() {
  ensure_lists();
  const int lanes = nthreads();
  ensure_lanes(lanes);
  kt_.resize(size());
  kr_.resize(size());
  slots_.assign(static_cast<std::size_t>(lanes), Slot{});
#pragma omp parallel num_threads(lanes)
  for (int L = omp_get_thread_num(); L < lanes; L += omp_get_num_threads())
    slots_[static_cast<std::size_t>(L)].v = lane_dt_min(L, lanes, walls_.data());
  double dtmin = std::numeric_limits<double>::infinity();
  for (const Slot& sl : slots_) dtmin = std::min(dtmin, sl.v);
  dt_ = safe_dt(settings_.dt_safety, dtmin);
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
//
// The work of a step is split into lanes (world.h), one per thread, each a contiguous run of
// balls that it alone writes: its internal pairs, every cross pair that touches it (a pair
// across two lanes is computed by both, identically), then the motion of its balls.  A lane
// reads a neighbouring lane's balls only through the halo, the copy published at the end of the
// previous step, so the threads meet at one barrier per step.  The threads stay in one parallel
// region until the Verlet list must be rebuilt (every ~100 steps); the rebuild decision, the
// time-step refresh and the wall motion are computed by every thread from the same data, so
// all reach the same result without talking.

// Forces and motion of one lane's balls for one step; returns the lane's largest squared
// displacement since the last list build.
double World::lane_step(int lane, int lanes, double h, double gy, bool record, int parity,
                        const Wall* walls, const Group* groups) {
  const LaneRange lr = lane_range(lane, lanes);
  kernel::Hot* __restrict HOT = hot_.data();
  kernel::Acc* __restrict ACC = acc_.data();
  // Only the last step of a call records the internal pairs' normal forces and normals
  // (reporting reads them between calls): the other steps save that memory traffic.
  const kernel::PairList internal{pi_.data(),  pj_.data(),  pmu_.data(), pfs_.data(),
                                  record ? pfn_.data() : nullptr, pnx_.data(), pny_.data()};
  // --- internal pairs, range by range, forces added straight into both balls ---
  // (the accumulators were zeroed by the ball loop of the previous step)
  for (std::size_t p = lr.p0; p < lr.p1; ++p) {
    const std::size_t b = part_[p], e = part_[p + 1];
    if (kind_ == kernel::Kind::avx2)
      kernel::accumulate_pairs_avx2(HOT, ACC, internal, prow_[b], prow_[e], h);
    else
      kernel::accumulate_pairs_scalar(HOT, ACC, internal, prow_[b], prow_[e], h);
  }
  // --- cross pairs touching the lane, ascending: each ball gets them after its internal ones ---
  const std::vector<std::uint32_t>& cl = lane_cross_[static_cast<std::size_t>(lane)];
  const kernel::CrossLane cross{HOT,
                                halo_.data() + static_cast<std::size_t>(parity) * halo_n_,
                                halo_slot_.data(),
                                ACC,
                                {ci_.data(), cj_.data(), cmu_.data(), cfs_.data(), cfn_.data(),
                                 cnx_.data(), cny_.data()},
                                cfs_j_.data(),
                                lr.b0,
                                lr.b1};
  kernel::accumulate_cross_scalar(cross, cl.data(), cl.size(), h);

  // --- ball loop: walls, gravity, damping, motion ---
  double* __restrict VX = vx_.data();
  double* __restrict VY = vy_.data();
  double* __restrict W = w_.data();
  double* __restrict FX = fx_.data();
  double* __restrict FY = fy_.data();
  double* __restrict TQ = tq_.data();
  double* __restrict XW = x_.data();
  double* __restrict YW = y_.data();
  double* __restrict TH = th_.data();
  const double* __restrict R = r_.data();
  const double* __restrict XREF = xref_.data();
  const double* __restrict YREF = yref_.data();
  const double* __restrict M = m_.data();
  const double* __restrict IM = inv_m_.data();
  const double* __restrict II = inv_i_.data();
  const double* __restrict AL = alpha_.data();
  const std::size_t* __restrict WROW = wrow_.data();
  double maxd2 = 0;
  for (std::size_t i = lr.b0; i < lr.b1; ++i) {
    double fx = ACC[i].fx, fy = ACC[i].fy, tq = ACC[i].tq;
    ACC[i] = kernel::Acc{0.0, 0.0, 0.0, 0.0};  // ready for the next step
    for (std::size_t e = WROW[i]; e < WROW[i + 1]; ++e) {
      const Wall& wl = walls[wwall_[e]];
      double cx, cy;
      law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, XW[i], YW[i], cx, cy);
      const double dx = XW[i] - cx, dy = YW[i] - cy;
      const double d = std::sqrt(std::max(dx * dx + dy * dy, 1e-300)), inv = 1.0 / d;
      const double nx = dx * inv, ny = dy * inv, ov = R[i] - d;
      const double a = R[i] - 0.5 * ov;
      double wvx = 0, wvy = 0;
      if (wl.group >= 0) {
        wvx = groups[wl.group].vx;
        wvy = groups[wl.group].vy;
      }
      const double vt = (VX[i] - wvx) * -ny + (VY[i] - wvy) * nx - W[i] * a;
      const double fn = law::normal_force(law::series(kn_[i], wl.kn), ov);
      const double fs = law::shear_force(wfs_[e], law::series(ks_[i], wl.ks), vt * h,
                                         law::pair_friction(mu_[i], wl.mu), fn);
      const double bx = fn * nx - fs * ny, by = fn * ny + fs * nx;
      wfs_[e] = fs;
      wfn_[e] = fn;
      wfx_[e] = bx;
      wfy_[e] = by;
      fx += bx;
      fy += by;
      tq += -a * fs;
    }
    fy += M[i] * gy;
    FX[i] = fx;
    FY[i] = fy;
    TQ[i] = tq;
    const double al = AL[i];
    const double vx = VX[i] + law::locally_damped(fx, VX[i], al) * IM[i] * h;
    const double vy = VY[i] + law::locally_damped(fy, VY[i], al) * IM[i] * h;
    const double wv = W[i] + law::locally_damped(tq, W[i], al) * II[i] * h;
    VX[i] = vx;
    VY[i] = vy;
    W[i] = wv;
    XW[i] += vx * h;
    YW[i] += vy * h;
    TH[i] += wv * h;
    HOT[i].x = XW[i];
    HOT[i].y = YW[i];
    HOT[i].vx = vx;
    HOT[i].vy = vy;
    HOT[i].w = wv;
    const double ex = XW[i] - XREF[i], ey = YW[i] - YREF[i];
    maxd2 = std::max(maxd2, ex * ex + ey * ey);
  }
  // --- publish the balls other lanes read during the next step ---
  kernel::Hot* next = halo_.data() + static_cast<std::size_t>(parity ^ 1) * halo_n_;
  for (const std::uint32_t b : lane_export_[static_cast<std::size_t>(lane)]) next[halo_slot_[b]] = HOT[b];
  return maxd2;
}

// Runs up to nsteps steps at time step h on `lanes` lanes, until a list rebuild is due;
// returns the steps done (at least 1).
long World::advance(long nsteps, double h, int lanes) {
  const auto T = static_cast<std::size_t>(lanes);
  // the halo the first step reads: the current records
  for (std::size_t L = 0; L < T; ++L)
    for (const std::uint32_t b : lane_export_[L]) halo_[halo_slot_[b]] = hot_[b];
  slots_.assign(3 * T, Slot{});  // max displacement (two step parities), time-step minimum
  kt_.resize(size());
  kr_.resize(size());
  // Every thread moves its own copy of the walls, identically: nothing shared is written
  // outside the lanes, so the rebuild decision needs no extra barrier.
  std::vector<std::vector<Wall>> walls(T, walls_);
  std::vector<std::vector<Group>> groups(T, groups_);
  std::vector<std::vector<double>> wdisp(T, wall_disp_);
  const double gy = -settings_.g_level * settings_.g0;
  const double skin = settings_.skin;
  const bool fixed = settings_.fixed_dt > 0;
  long done = 0;
#pragma omp parallel num_threads(lanes)
  {
    const int t = omp_get_thread_num(), nth = omp_get_num_threads();
    std::vector<Wall>& wl = walls[static_cast<std::size_t>(t)];
    std::vector<Group>& gr = groups[static_cast<std::size_t>(t)];
    std::vector<double>& wd = wdisp[static_cast<std::size_t>(t)];
    double step_h = h, clock = time_;
    long age = dt_age_;
    long s = 0;
    auto max_slot = [&](long step) {
      double m = 0;
      for (std::size_t L = 0; L < T; ++L) m = std::max(m, slots_[static_cast<std::size_t>(step & 1) * T + L].v);
      return m;
    };
    for (; s < nsteps; ++s) {
      if (s > 0) {
        // the list check of ensure_lists(), on the displacements of the step just done
        double wmax = 0;
        for (const double d : wd) wmax = std::max(wmax, d);
        const double dmax = std::sqrt(max_slot(s - 1));
        if (2.0 * dmax > skin || dmax + wmax > skin) break;
        if (!fixed && age >= settings_.dt_refresh_steps) {
          for (int L = t; L < lanes; L += nth)
            slots_[2 * T + static_cast<std::size_t>(L)].v = lane_dt_min(L, lanes, wl.data());
#pragma omp barrier
          double dtmin = std::numeric_limits<double>::infinity();
          for (std::size_t L = 0; L < T; ++L) dtmin = std::min(dtmin, slots_[2 * T + L].v);
          step_h = safe_dt(settings_.dt_safety, dtmin);
          age = 0;
        }
      }
      const bool record = s + 1 == nsteps;
      for (int L = t; L < lanes; L += nth)
        slots_[static_cast<std::size_t>(s & 1) * T + static_cast<std::size_t>(L)].v =
            lane_step(L, lanes, step_h, gy, record, static_cast<int>(s & 1), wl.data(), gr.data());
      // rigid wall groups translate with their prescribed velocity
      for (std::size_t w = 0; w < wl.size(); ++w) {
        Wall& x = wl[w];
        if (x.group < 0) continue;
        const Group& g = gr[x.group];
        const double ddx = g.vx * step_h, ddy = g.vy * step_h;
        x.ax += ddx;
        x.ay += ddy;
        x.bx += ddx;
        x.by += ddy;
        wd[w] += std::hypot(ddx, ddy);
      }
      for (Group& g : gr) {
        g.dx += g.vx * step_h;
        g.dy += g.vy * step_h;
      }
      clock += step_h;
      ++age;
#pragma omp barrier
    }
    if (t == 0) {
      walls_ = wl;
      groups_ = gr;
      wall_disp_ = wd;
      max_disp2_ = max_slot(s - 1);
      dt_ = fixed ? dt_ : step_h;
      dt_age_ = age;
      time_ = clock;
      steps_ += s;
      done = s;
    }
  }
  return done;
}

void World::step(long nsteps) {
  long done = 0;
  while (done < nsteps) {
    ensure_lists();
    const double h = dt();
    if (hot_dirty_ || hot_.size() != size()) refresh_hot();
    const int lanes = nthreads();
    ensure_lanes(lanes);
    done += advance(nsteps - done, h, lanes);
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
  double sunb = 0, ske = 0;
  std::size_t free_balls = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (inv_m_[i] == 0.0) continue;
    sunb += std::hypot(fx_[i], fy_[i]);
    ske += 0.5 * m_[i] * (vx_[i] * vx_[i] + vy_[i] * vy_[i]) + 0.5 * w_[i] * w_[i] / inv_i_[i];
    ++free_balls;
  }
  double sf = 0, sf2 = 0, fmax = 0;
  std::size_t cbb = 0, cbw = 0;
  auto add = [&](double fn, double fs) {
    const double f = std::hypot(fn, fs);
    sf += f;
    sf2 += f * f;
    fmax = std::max(fmax, f);
  };
  for_each_touching_pair([&](std::size_t, std::size_t, double, double, double fn, double fs) {
    add(fn, fs);
    ++cbb;
  });
  for (std::size_t e = 0; e < wfn_.size(); ++e)
    if (wfn_[e] > 0.0) {
      add(wfn_[e], wfs_[e]);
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
  // nothing pushes.
  d.unbalanced_ratio = d.mean_contact_force_N > 0.0
                           ? d.mean_unbalanced_N / d.mean_contact_force_N
                           : (d.mean_unbalanced_N > 0.0 ? 1.0 : 0.0);
  d.coordination = free_balls ? static_cast<double>(2 * cbb + cbw) / static_cast<double>(free_balls)
                              : 0.0;
  return d;
}

std::vector<ContactRecord> World::contacts() const {
  std::vector<ContactRecord> out;
  for_each_touching_pair([&](std::size_t i, std::size_t j, double nx, double ny, double fn,
                             double fs) {
    ContactRecord c;
    c.i = static_cast<int>(i);
    c.j = static_cast<int>(j);
    c.lx = x_[j] - x_[i];
    c.ly = y_[j] - y_[i];
    c.nx = nx;
    c.ny = ny;
    // contact point from the current positions along the normal the step used
    const double ov = r_[i] + r_[j] - std::hypot(c.lx, c.ly);
    const double ai = r_[i] - 0.5 * ov;
    c.cx = x_[i] + ai * nx;
    c.cy = y_[i] + ai * ny;
    c.fn = fn;
    c.fs = fs;
    out.push_back(c);
  });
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
      if (!(d > 0.0)) continue;
      c.nx = dx / d;
      c.ny = dy / d;
      // the contact point sits mid-overlap, at the lever arm r - overlap/2 the step uses
      const double arm = r_[i] - 0.5 * (r_[i] - d);
      c.cx = x_[i] - arm * c.nx;
      c.cy = y_[i] - arm * c.ny;
      c.lx = c.cx - x_[i];  // from the ball centre to the contact point
      c.ly = c.cy - y_[i];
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
  // Grow in chunks as the bytes arrive, so a corrupt length cannot make us allocate gigabytes
  // before finding the stream too short.
  constexpr std::uint64_t kChunk = std::uint64_t{1} << 16;
  v.clear();
  for (std::uint64_t done = 0; done < n;) {
    const std::uint64_t c = std::min(kChunk, n - done);
    v.resize(static_cast<std::size_t>(done + c));
    in.read(reinterpret_cast<char*>(v.data() + done), static_cast<std::streamsize>(c * sizeof(T)));
    if (!in) throw std::runtime_error("world state is truncated");
    done += c;
  }
}
}  // namespace

std::uint64_t World::state_hash() const {
  Fnv f;
  f.vec(x_), f.vec(y_), f.vec(th_), f.vec(vx_), f.vec(vy_), f.vec(w_);
  f.vec(pfs_), f.vec(cfs_), f.vec(wfs_);
  for (const Wall& w : walls_) f.bytes(&w, sizeof(Wall));
  f.bytes(&time_, sizeof time_);
  return f.h;
}

void World::save_state(std::ostream& o) const {
  const std::uint32_t magic = 0x53435257;  // "SCRW"
  put(o, magic);
  // field by field: a struct's padding bytes must not reach the file
  put(o, settings_.g_level), put(o, settings_.g0), put(o, settings_.dt_safety);
  put(o, settings_.fixed_dt), put(o, settings_.dt_refresh_steps), put(o, settings_.skin);
  put(o, settings_.threads);
  put(o, time_), put(o, steps_), put(o, rebuilds_), put(o, next_id_), put(o, dt_);
  put(o, dt_age_), put(o, max_disp2_);
  const std::uint8_t flags = static_cast<std::uint8_t>((dt_dirty_ ? 1 : 0) | (lists_dirty_ ? 2 : 0));
  put(o, flags);
  put_vec(o, x_), put_vec(o, y_), put_vec(o, th_), put_vec(o, vx_), put_vec(o, vy_);
  put_vec(o, w_), put_vec(o, fx_), put_vec(o, fy_), put_vec(o, tq_), put_vec(o, r_);
  put_vec(o, m_), put_vec(o, inv_m_), put_vec(o, inv_i_), put_vec(o, kn_), put_vec(o, ks_);
  put_vec(o, mu_), put_vec(o, alpha_), put_vec(o, rho_), put_vec(o, tag_), put_vec(o, id_);
  put_vec(o, xref_), put_vec(o, yref_), put_vec(o, wall_disp_);
  put_vec(o, part_), put_vec(o, prow_), put_vec(o, pj_), put_vec(o, pfs_);
  put_vec(o, pfn_), put_vec(o, pnx_), put_vec(o, pny_);
  put_vec(o, crow_), put_vec(o, ci_), put_vec(o, cj_), put_vec(o, cfs_);
  put_vec(o, cfn_), put_vec(o, cnx_), put_vec(o, cny_);
  put_vec(o, wrow_), put_vec(o, wwall_), put_vec(o, wfs_), put_vec(o, wfn_);
  put_vec(o, wfx_), put_vec(o, wfy_);
  put_vec(o, walls_);
  put_vec(o, groups_);
}

void World::load_state(std::istream& in) {
  std::uint32_t magic = 0;
  get(in, magic);
  if (magic != 0x53435257) throw std::runtime_error("not a scarp world state");
  World w;
  get(in, w.settings_.g_level), get(in, w.settings_.g0), get(in, w.settings_.dt_safety);
  get(in, w.settings_.fixed_dt), get(in, w.settings_.dt_refresh_steps), get(in, w.settings_.skin);
  get(in, w.settings_.threads);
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
  get_vec(in, w.part_, L), get_vec(in, w.prow_, L), get_vec(in, w.pj_, L), get_vec(in, w.pfs_, L);
  get_vec(in, w.pfn_, L), get_vec(in, w.pnx_, L), get_vec(in, w.pny_, L);
  get_vec(in, w.crow_, L), get_vec(in, w.ci_, L), get_vec(in, w.cj_, L), get_vec(in, w.cfs_, L);
  std::vector<double> cfn, cnx, cny;
  get_vec(in, cfn, L), get_vec(in, cnx, L), get_vec(in, cny, L);
  get_vec(in, w.wrow_, L), get_vec(in, w.wwall_, L), get_vec(in, w.wfs_, L), get_vec(in, w.wfn_, L);
  get_vec(in, w.wfx_, L), get_vec(in, w.wfy_, L);
  get_vec(in, w.walls_, L);
  get_vec(in, w.groups_, L);
  const std::size_t n = w.x_.size();
  const auto same = [n](const auto& v) { return v.size() == n; };
  const auto csr = [n](const std::vector<std::size_t>& row, std::size_t len) {
    if (row.size() != n + 1 || row.front() != 0 || row.back() != len) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (row[i] > row[i + 1]) return false;
    return true;
  };
  if (!(same(w.y_) && same(w.th_) && same(w.vx_) && same(w.vy_) && same(w.w_) && same(w.fx_) &&
        same(w.fy_) && same(w.tq_) && same(w.r_) && same(w.m_) && same(w.inv_m_) &&
        same(w.inv_i_) && same(w.kn_) && same(w.ks_) && same(w.mu_) && same(w.alpha_) &&
        same(w.rho_) && same(w.tag_) && same(w.id_) && same(w.xref_) && same(w.yref_)) ||
      !csr(w.prow_, w.pj_.size()) || !csr(w.crow_, w.cj_.size()) ||
      !csr(w.wrow_, w.wwall_.size()) || w.pfs_.size() != w.pj_.size() ||
      w.ci_.size() != w.cj_.size() || w.cfs_.size() != w.cj_.size() ||
      w.pfn_.size() != w.pj_.size() || w.pnx_.size() != w.pj_.size() ||
      w.pny_.size() != w.pj_.size() || cfn.size() != w.cj_.size() ||
      cnx.size() != w.cj_.size() || cny.size() != w.cj_.size() ||
      w.wfs_.size() != w.wwall_.size() || w.wfn_.size() != w.wwall_.size() ||
      w.wfx_.size() != w.wwall_.size() || w.wfy_.size() != w.wwall_.size() ||
      w.wall_disp_.size() != w.walls_.size() || w.part_.size() != kPartitions + 1)
    throw std::runtime_error("world state arrays are inconsistent");
  for (std::size_t p = 0; p <= kPartitions; ++p)
    if (w.part_[p] != p * n / kPartitions) throw std::runtime_error("world state arrays are inconsistent");
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = w.prow_[i]; k < w.prow_[i + 1]; ++k)
      if (w.pj_[k] <= static_cast<int>(i) || static_cast<std::size_t>(w.pj_[k]) >= n)
        throw std::runtime_error("world state has a bad pair index");
    for (std::size_t k = w.crow_[i]; k < w.crow_[i + 1]; ++k)
      if (w.ci_[k] != static_cast<int>(i) || w.cj_[k] <= static_cast<int>(i) ||
          static_cast<std::size_t>(w.cj_[k]) >= n)
        throw std::runtime_error("world state has a bad pair index");
  }
  // internal pairs must stay inside their index range (the scatter relies on it)
  for (std::size_t p = 0; p < kPartitions; ++p)
    for (std::size_t i = w.part_[p]; i < w.part_[p + 1]; ++i)
      for (std::size_t k = w.prow_[i]; k < w.prow_[i + 1]; ++k)
        if (static_cast<std::size_t>(w.pj_[k]) >= w.part_[p + 1])
          throw std::runtime_error("world state has a bad pair index");
  for (int ww : w.wwall_)
    if (ww < 0 || static_cast<std::size_t>(ww) >= w.walls_.size())
      throw std::runtime_error("world state has a bad wall index");
  for (const Wall& wl : w.walls_)
    if (wl.group >= 0 && static_cast<std::size_t>(wl.group) >= w.groups_.size())
      throw std::runtime_error("world state has a bad wall group");
  w.pi_.resize(w.pj_.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = w.prow_[i]; k < w.prow_[i + 1]; ++k) w.pi_[k] = static_cast<int>(i);
  w.reset_cross_outputs();
  w.cfn_ = std::move(cfn), w.cnx_ = std::move(cnx), w.cny_ = std::move(cny);
  w.hot_dirty_ = true;
  w.dt_dirty_ = flags & 1;
  w.lists_dirty_ = flags & 2;
  w.params_dirty_ = true;
  *this = std::move(w);
}

}  // namespace scarp
