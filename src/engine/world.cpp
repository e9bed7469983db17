#include "engine/world.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <numbers>
#include <numeric>
#include <ostream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "engine/contact_law.h"
#include "engine/wall_kernel.h"

namespace scarp {

namespace {
// One ball's wall candidates resolved (kernel::resolve_wall_contacts), on the stack for the
// usual handful of walls.
struct WallScratch {
  static constexpr std::size_t kStack = 16;
  kernel::WallGeometry gs[kStack];
  unsigned char ls[kStack];
  std::vector<kernel::WallGeometry> gv;
  std::vector<unsigned char> lv;
  const kernel::WallGeometry* g;
  const unsigned char* live;
  WallScratch(const Wall* walls, const int* cand, std::size_t n, double x, double y, double r) {
    kernel::WallGeometry* pg = gs;
    unsigned char* pl = ls;
    if (n > kStack) {
      gv.resize(n), lv.resize(n);
      pg = gv.data(), pl = lv.data();
    }
    kernel::resolve_wall_contacts(walls, cand, n, x, y, r, pg, pl);
    g = pg, live = pl;
  }
};
}  // namespace


// Small worlds run on one thread (Settings::serial_below): there the barriers cost more than
// the work.  Results do not depend on the thread count, so this changes only the speed.
int World::max_threads() const {
  if (x_.size() < settings_.serial_below) return 1;
  constexpr int kMaxThreads = 256;
  const int want = settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
  return std::clamp(want, 1, kMaxThreads);
}

int World::nthreads() const {
  const int want = max_threads();
  if (!governed()) return want;
  return std::min(want, governor_.threads());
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

namespace {
// A wall must have a length (a sliding one may start as a point), finite ends, a side of
// -1, 0, +1 and groups >= -1.
void check_wall(const Wall& w) {
  const double len = std::hypot(w.bx - w.ax, w.by - w.ay);
  const bool sliding = w.end_a_group != kEndFollowsWall;
  if (!std::isfinite(len) || !(len > 0.0 || (sliding && len == 0.0)))
    throw std::invalid_argument("wall has zero length");
  if (w.side < -1 || w.side > 1) throw std::invalid_argument("wall side must be -1, 0 or 1");
  if (w.group < -1 || (sliding && w.end_a_group < -1))
    throw std::invalid_argument("wall group must be >= -1");
  if (!(w.mu_r >= 0.0) || !std::isfinite(w.mu_r))
    throw std::invalid_argument("wall rolling friction must be >= 0");
}
}  // namespace

void World::add_group_of(const Wall& w) {
  for (const int g : {w.group, w.end_a_group})
    if (g >= 0 && static_cast<std::size_t>(g) >= groups_.size())
      groups_.resize(static_cast<std::size_t>(g) + 1);
}

std::size_t World::add_wall(const Wall& w) {
  check_wall(w);
  walls_.push_back(w);
  wall_disp_.push_back(0);
  add_group_of(w);
  lists_dirty_ = true;
  dt_dirty_ = true;
  update_rolling();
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

void World::ensure_hot() {
  if (hot_dirty_ || hot_.size() != size()) refresh_hot();
}

void World::refresh_hot() {
  const Profile::Scope timed(profile_, "hot records");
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

void World::set_wall(std::size_t k, const Wall& w) {
  if (k >= walls_.size()) throw std::invalid_argument("set_wall: no such wall");
  check_wall(w);
  walls_[k] = w;
  wall_disp_[k] = 0;
  add_group_of(w);
  for (std::size_t e = 0; e < wwall_.size(); ++e)
    if (wwall_[e] == static_cast<int>(k)) {
      wfs_[e] = wfn_[e] = wfx_[e] = wfy_[e] = 0.0;
      if (rolling_) wmr_[e] = 0.0;
    }
  lists_dirty_ = true;
  dt_dirty_ = true;
  update_rolling();
}

void World::set_wall_friction(std::size_t w, double mu) { walls_[w].mu = mu; }

void World::set_rolling_friction(double mu_r) {
  if (!(mu_r >= 0.0) || !std::isfinite(mu_r)) throw std::invalid_argument("rolling friction must be >= 0");
  mu_r_ = mu_r;
  update_rolling();
}

void World::set_wall_rolling_friction(std::size_t w, double mu_r) {
  if (w >= walls_.size()) throw std::invalid_argument("set_wall_rolling_friction: no such wall");
  if (!(mu_r >= 0.0) || !std::isfinite(mu_r)) throw std::invalid_argument("rolling friction must be >= 0");
  walls_[w].mu_r = mu_r;
  update_rolling();
}

// The rolling arrays exist only while some coefficient is positive, so a world without rolling
// resistance carries, steps, hashes and saves nothing it did not before.  (Switched on, the
// history starts at zero; switched off, it is dropped: with a zero cap it would be zero.)
void World::update_rolling() {
  bool on = mu_r_ > 0.0;
  for (const Wall& wl : walls_) on = on || wl.mu_r > 0.0;
  if (on == rolling_) return;
  rolling_ = on;
  if (on) {
    pmr_.assign(pj_.size(), 0.0);
    cmr_.assign(cj_.size(), 0.0);
    wmr_.assign(wwall_.size(), 0.0);
  } else {
    pmr_.clear(), cmr_.clear(), wmr_.clear();
  }
  lanes_stale_ = true;
  dt_dirty_ = true;
}

void World::remove_balls(const std::vector<char>& remove) {
  const std::size_t n = size();
  if (remove.size() != n) throw std::invalid_argument("remove mask has the wrong size");
  std::vector<std::size_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (!remove[i]) keep.push_back(i);
  reorder(keep);
}

std::vector<std::size_t> World::spatial_order(double cell) const {
  const std::size_t n = size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (n == 0) return order;
  double xmin = x_[0], ymin = y_[0], rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, x_[i]);
    ymin = std::min(ymin, y_[i]);
    rmax = std::max(rmax, r_[i]);
  }
  if (!(cell > 0.0)) cell = 2.0 * rmax;
  if (!(cell > 0.0)) return order;
  // Integer cells (the key depends on the positions alone, never on the threads); rows of
  // cells from the bottom, each left to right; ties keep the index order.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> key(n);
  for (std::size_t i = 0; i < n; ++i)
    key[i] = {static_cast<std::uint64_t>((y_[i] - ymin) / cell),
              static_cast<std::uint64_t>((x_[i] - xmin) / cell)};
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  return order;
}

void World::reorder(const std::vector<std::size_t>& order) {
  const std::size_t n = size(), m = order.size();
  std::vector<int> map(n, -1);  // old index -> new
  for (std::size_t k = 0; k < m; ++k) {
    if (order[k] >= n) throw std::invalid_argument("reorder: ball index out of range");
    if (map[order[k]] >= 0) throw std::invalid_argument("reorder: a ball is listed twice");
    map[order[k]] = static_cast<int>(k);
  }
  auto take = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out(m);
    for (std::size_t k = 0; k < m; ++k) out[k] = v[order[k]];
    v = std::move(out);
  };
  take(x_), take(y_), take(th_), take(vx_), take(vy_), take(w_);
  take(fx_), take(fy_), take(tq_), take(r_), take(m_), take(inv_m_);
  take(inv_i_), take(kn_), take(ks_), take(mu_), take(alpha_), take(rho_);
  take(tag_), take(id_), take(xref_), take(yref_);
  hot_dirty_ = true;

  // Keep the shear history of surviving pairs, renumbered, as one row per ball (internal and
  // cross merged) under the pair's new first ball; the rebuild below looks history up by
  // (i, j) in these rows.  (Kept in the old rows' order: with the order unchanged, as after a
  // removal, the rows are exactly those the rebuild had before.)
  std::vector<std::size_t> nrow(m + 1, 0);
  // (A pair whose two balls swap order keeps its shear force, which turns with the normal, and
  // negates its rolling moment, which is the one on the second ball.)
  struct Kept {
    int i, j;
    double fs, mr;
  };
  std::vector<Kept> kept;
  if (prow_.size() == n + 1 && crow_.size() == n + 1) {
    auto keep_pair = [&](std::size_t i, int j, double fs, double mr) {
      const int a = map[i], b = map[static_cast<std::size_t>(j)];
      if (a < 0 || b < 0 || (fs == 0.0 && mr == 0.0)) return;
      kept.push_back({std::min(a, b), std::max(a, b), fs, a < b ? mr : -mr});
      ++nrow[static_cast<std::size_t>(std::min(a, b)) + 1];
    };
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = prow_[i]; k < prow_[i + 1]; ++k)
        keep_pair(i, pj_[k], pfs_[k], rolling_ ? pmr_[k] : 0.0);
      for (std::size_t k = crow_[i]; k < crow_[i + 1]; ++k)
        keep_pair(i, cj_[k], cfs_[k], rolling_ ? cmr_[k] : 0.0);
    }
  }
  for (std::size_t i = 0; i < m; ++i) nrow[i + 1] += nrow[i];
  pj_.assign(kept.size(), 0);
  pfs_.assign(kept.size(), 0.0);
  if (rolling_) pmr_.assign(kept.size(), 0.0);
  {
    std::vector<std::size_t> fill(nrow.begin(), nrow.end() - 1);
    for (const Kept& e : kept) {
      const std::size_t q = fill[static_cast<std::size_t>(e.i)]++;
      pj_[q] = e.j;
      pfs_[q] = e.fs;
      if (rolling_) pmr_[q] = e.mr;
    }
  }
  prow_ = std::move(nrow);
  crow_.assign(m + 1, 0);
  ci_.clear(), cj_.clear(), cfs_.clear(), cmr_.clear();
  std::vector<std::size_t> nwrow(m + 1, 0);
  std::vector<int> nww;
  std::vector<double> nwfs, nwmr;
  if (wrow_.size() == n + 1) {
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = order[k];
      for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e) {
        const double mr = rolling_ ? wmr_[e] : 0.0;
        if (wfs_[e] == 0.0 && mr == 0.0) continue;
        nww.push_back(wwall_[e]);
        nwfs.push_back(wfs_[e]);
        if (rolling_) nwmr.push_back(mr);
        ++nwrow[k + 1];
      }
    }
  }
  for (std::size_t i = 0; i < m; ++i) nwrow[i + 1] += nwrow[i];
  wrow_ = std::move(nwrow);
  wwall_ = std::move(nww);
  wfs_ = std::move(nwfs);
  wmr_ = std::move(nwmr);
  rebuild_lists();  // keeps every pair array consistent with the new numbering
}

// ---------------------------------------------------------------------------------------------
// Neighbour lists: a cell grid of side 2 r_max + skin bins the balls (counting sort, O(N));
// each ball's row holds its candidates j > i within r_i + r_j + skin, sorted by j, split into
// internal and cross pairs (see world.h).  Lists are rebuilt only when some ball has moved more
// than skin/2 (or a ball plus a wall more than skin) since the last build.  Shear history moves
// from the old rows to the new ones by a search of the (short) old rows of the same ball.
void World::rebuild_lists() {
  const Profile::Scope timed(profile_, "neighbour lists");
  const std::size_t n = size();
  const double skin = settings_.skin;
  ++rebuilds_;
  ListScratch& S = ls_;

  // the old lists, kept for the history transfer (rows of balls appended since are empty)
  std::swap(S.pj, pj_), std::swap(S.cj, cj_), std::swap(S.ww, wwall_);
  std::swap(S.pfs, pfs_), std::swap(S.cfs, cfs_), std::swap(S.wfs, wfs_);
  if (rolling_) std::swap(S.pmr, pmr_), std::swap(S.cmr, cmr_), std::swap(S.wmr, wmr_);
  std::swap(S.prow, prow_), std::swap(S.crow, crow_), std::swap(S.wrow, wrow_);
  for (std::vector<std::size_t>* row : {&S.prow, &S.crow, &S.wrow})
    row->resize(n + 1, row->empty() ? 0 : row->back());

  part_.resize(kPartitions + 1);
  for (std::size_t p = 0; p <= kPartitions; ++p) part_[p] = p * n / kPartitions;
  auto range_end = [&](std::size_t i) {  // the end of ball i's index range
    std::size_t p = i * kPartitions / (n > 0 ? n : 1);
    while (p > 0 && part_[p] > i) --p;
    while (part_[p + 1] <= i) ++p;
    return part_[p + 1];
  };

  // the cell grid: balls binned by a counting sort, stable in ball index
  // The cells are a hair wider than the largest cut-off (2 r_max + skin), so a pair within its
  // cut-off is never two cells apart whatever the rounding of the binning; the lists do not
  // depend on the grid (each row is every candidate, sorted by index), only their cost does.
  double xmin = 0, ymin = 0, h = 1, rmax = 0;
  std::size_t gx = 1, gy = 1;
  if (n > 0) {
    double xmax = x_[0], ymax = y_[0];
    xmin = x_[0], ymin = y_[0];
    for (std::size_t i = 0; i < n; ++i) {
      xmin = std::min(xmin, x_[i]);
      xmax = std::max(xmax, x_[i]);
      ymin = std::min(ymin, y_[i]);
      ymax = std::max(ymax, y_[i]);
      rmax = std::max(rmax, r_[i]);
    }
    h = 2.0 * rmax + skin;
    // Guard the grid size against scattered balls (the run guards report them; the grid must
    // not exhaust memory first).
    const double maxcells = 4.0 * static_cast<double>(n) + 1024.0;
    while (((xmax - xmin) / h + 1.0) * ((ymax - ymin) / h + 1.0) > maxcells) h *= 2.0;
    h *= 1.0 + 1e-9;
    gx = static_cast<std::size_t>((xmax - xmin) / h) + 1;
    gy = static_cast<std::size_t>((ymax - ymin) / h) + 1;
  }
  // (multiplications, not divisions: the binning is a third of a rebuild's serial time, and
  // rebuilds are every ~6 steps while a deposit falls)
  const double inv_h = 1.0 / h;
  S.cell.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = std::min(gx - 1, static_cast<std::size_t>((x_[i] - xmin) * inv_h));
    const auto cy = std::min(gy - 1, static_cast<std::size_t>((y_[i] - ymin) * inv_h));
    S.cell[i] = static_cast<std::uint32_t>(cy * gx + cx);
  }
  // (cstart[c + 1] counts, then ends, then, filled from the last ball down, starts cell c:
  // stable in ball index with no cursor array; shifted down one, cstart[c] starts cell c)
  S.cstart.assign(gx * gy + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++S.cstart[S.cell[i] + 1];
  for (std::size_t c = 0; c < gx * gy; ++c) S.cstart[c + 1] += S.cstart[c];
  S.items.resize(n);
  for (std::size_t i = n; i-- > 0;) S.items[--S.cstart[S.cell[i] + 1]] = static_cast<int>(i);
  std::copy(S.cstart.begin() + 1, S.cstart.end(), S.cstart.begin());
  S.cstart.back() = static_cast<std::uint32_t>(n);
  S.nint.resize(n), S.ncross.resize(n), S.nwall.resize(n);
  const int nt = nthreads();
  S.rows.resize(static_cast<std::size_t>(nt));
  S.cand.resize(static_cast<std::size_t>(nt));
  S.walls.resize(static_cast<std::size_t>(nt));
  prow_.resize(n + 1), crow_.resize(n + 1), wrow_.resize(n + 1);

  // Each wall's box, widened by the largest reach and a margin far above rounding: a ball
  // outside it is farther than its reach from the wall's own box, so the exact test below
  // would say no (four compares for most balls and walls, instead of that test).
  S.wbox.resize(walls_.size());
  {
    const double widen = (rmax + skin) * (1.0 + 1e-6) + 1e-9;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const Wall& wl = walls_[w];
      S.wbox[w] = {std::min(wl.ax, wl.bx) - widen, std::max(wl.ax, wl.bx) + widen,
                   std::min(wl.ay, wl.by) - widen, std::max(wl.ay, wl.by) + widen};
    }
  }
  auto near_wall = [&](std::size_t i, std::size_t w) {
    const ListScratch::Box& box = S.wbox[w];
    if (x_[i] < box.x0 || x_[i] > box.x1 || y_[i] < box.y0 || y_[i] > box.y1) return false;
    const Wall& wl = walls_[w];
    // far from the segment's bounding box: far from the segment (the balls the widened box
    // let through at its corners)
    const double bx = std::max({0.0, std::min(wl.ax, wl.bx) - x_[i], x_[i] - std::max(wl.ax, wl.bx)});
    const double by = std::max({0.0, std::min(wl.ay, wl.by) - y_[i], y_[i] - std::max(wl.ay, wl.by)});
    const double reach = r_[i] + skin;
    if (bx * bx + by * by >= reach * reach) return false;
    double cx, cy;
    law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, x_[i], y_[i], cx, cy);
    const double dx = x_[i] - cx, dy = y_[i] - cy, cut = r_[i] + skin;
    return dx * dx + dy * dy < cut * cut;
  };
  // the history of pair (i, j) in the old rows of i (short: a search is cheap): its shear
  // force, and its rolling moment into *mr when rolling
  auto old_history = [&](std::size_t i, int j, double* mr) {
    for (std::size_t e = S.prow[i]; e < S.prow[i + 1]; ++e)
      if (S.pj[e] == j) {
        if (mr) *mr = S.pmr[e];
        return S.pfs[e];
      }
    for (std::size_t e = S.crow[i]; e < S.crow[i + 1]; ++e)
      if (S.cj[e] == j) {
        if (mr) *mr = S.cmr[e];
        return S.cfs[e];
      }
    if (mr) *mr = 0.0;
    return 0.0;
  };

#pragma omp parallel num_threads(nt)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto T = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t lo = t * n / T, hi = (t + 1) * n / T;
    // Each thread's buffers, moved out of the scratch for the build and back after it: their
    // headers (begin, end) are written at every row, and side by side in S.rows they share a
    // cache line between the threads (false sharing made pass 1 no faster on two threads).
    std::vector<int> buf = std::move(S.rows[t]);
    std::vector<int> wbuf = std::move(S.walls[t]);
    std::vector<int> cand = std::move(S.cand[t]);
    buf.clear();
    wbuf.clear();
    const int* __restrict items = S.items.data();
    const double* __restrict X = x_.data();
    const double* __restrict Y = y_.data();
    const double* __restrict RR = r_.data();
    // Pass 1: each ball's candidates j > i within r_i + r_j + skin, sorted by j, split at the
    // end of its index range into internal and cross pairs; and its walls.
    // (Branch-free: whether an item is a candidate is a coin toss the predictor loses, so
    // every item is written and the count advances by the test.)
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t start = buf.size();
      const std::size_t c = S.cell[i], cx = c % gx, cy = c / gx;
      const double xi = x_[i], yi = y_[i], ri = r_[i];
      const int ii = static_cast<int>(i);
      const std::size_t x0 = cx > 0 ? cx - 1 : 0, x1 = std::min(gx - 1, cx + 1);
      const std::size_t y0 = cy > 0 ? cy - 1 : 0, y1 = std::min(gy - 1, cy + 1);
      std::size_t span = 0;
      for (std::size_t yy = y0; yy <= y1; ++yy) span += S.cstart[yy * gx + x1 + 1] - S.cstart[yy * gx + x0];
      if (cand.size() < span) cand.resize(2 * span);
      int* __restrict out = cand.data();
      std::size_t m = 0;
      for (std::size_t yy = y0; yy <= y1; ++yy)
        for (std::size_t e = S.cstart[yy * gx + x0]; e < S.cstart[yy * gx + x1 + 1]; ++e) {
          const int j = items[e];
          const auto uj = static_cast<std::size_t>(j);
          const double dx = X[uj] - xi, dy = Y[uj] - yi, cut = ri + RR[uj] + skin;
          out[m] = j;
          m += static_cast<std::size_t>((j > ii) & (dx * dx + dy * dy < cut * cut));
        }
      for (std::size_t a = 1; a < m; ++a)  // insertion sort: rows are short
        for (std::size_t b = a; b > 0 && out[b - 1] > out[b]; --b) std::swap(out[b - 1], out[b]);
      buf.insert(buf.end(), out, out + m);
      const auto end = static_cast<int>(range_end(i));
      const auto split = std::lower_bound(buf.begin() + static_cast<std::ptrdiff_t>(start), buf.end(), end);
      S.nint[i] = static_cast<std::uint32_t>(split - (buf.begin() + static_cast<std::ptrdiff_t>(start)));
      S.ncross[i] = static_cast<std::uint32_t>(buf.end() - split);
      const std::size_t wstart = wbuf.size();
      for (std::size_t w = 0; w < walls_.size(); ++w)
        if (near_wall(i, w)) wbuf.push_back(static_cast<int>(w));
      S.nwall[i] = static_cast<std::uint32_t>(wbuf.size() - wstart);
    }
#pragma omp barrier
    // (the master thread grows the lists: in another thread's malloc arena a grown list
    // leaves its old block where the main thread cannot reuse it, 30-50 B per ball of peak)
#pragma omp masked
    {
      prow_[0] = crow_[0] = wrow_[0] = 0;
      for (std::size_t i = 0; i < n; ++i) {
        prow_[i + 1] = prow_[i] + S.nint[i];
        crow_[i + 1] = crow_[i] + S.ncross[i];
        wrow_[i + 1] = wrow_[i] + S.nwall[i];
      }
      const std::size_t np = prow_[n], nc = crow_[n], nw = wrow_[n];
      pi_.resize(np), pj_.resize(np), pfs_.resize(np), pfn_.resize(np), pnx_.resize(np), pny_.resize(np);
      pmu_.resize(np), cmu_.resize(nc);
      ci_.resize(nc), cj_.resize(nc), cfs_.resize(nc);
      wwall_.resize(nw), wfs_.resize(nw), wfn_.resize(nw), wfx_.resize(nw), wfy_.resize(nw);
      if (rolling_) pmr_.resize(np), cmr_.resize(nc), wmr_.resize(nw);
    }
#pragma omp barrier
    // Pass 2: each thread writes its own rows, with the shear history of surviving pairs.
    std::size_t q = 0, qw = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      for (std::size_t p = prow_[i]; p < prow_[i + 1]; ++p) {
        const int j = buf[q++];
        pi_[p] = static_cast<int>(i);
        pj_[p] = j;
        pmu_[p] = law::pair_friction(mu_[i], mu_[static_cast<std::size_t>(j)]);
        pfs_[p] = old_history(i, j, rolling_ ? &pmr_[p] : nullptr);
        pfn_[p] = pnx_[p] = pny_[p] = 0.0;
      }
      for (std::size_t p = crow_[i]; p < crow_[i + 1]; ++p) {
        const int j = buf[q++];
        ci_[p] = static_cast<int>(i);
        cj_[p] = j;
        cmu_[p] = law::pair_friction(mu_[i], mu_[static_cast<std::size_t>(j)]);
        cfs_[p] = old_history(i, j, rolling_ ? &cmr_[p] : nullptr);
      }
      for (std::size_t k = wrow_[i]; k < wrow_[i + 1]; ++k) {
        wwall_[k] = wbuf[qw++];
        wfs_[k] = wfn_[k] = wfx_[k] = wfy_[k] = 0.0;
        if (rolling_) wmr_[k] = 0.0;
        for (std::size_t e = S.wrow[i]; e < S.wrow[i + 1]; ++e)
          if (S.ww[e] == wwall_[k]) {
            wfs_[k] = S.wfs[e];
            if (rolling_) wmr_[k] = S.wmr[e];
            break;
          }
      }
      xref_[i] = x_[i];
      yref_[i] = y_[i];
    }
    S.rows[t] = std::move(buf);  // (their pages, for the next build)
    S.walls[t] = std::move(wbuf);
    S.cand[t] = std::move(cand);
  }
  reset_cross_outputs();
  max_disp2_ = 0;
  std::fill(wall_disp_.begin(), wall_disp_.end(), 0.0);
  lists_dirty_ = false;
  params_dirty_ = false;  // the pair frictions were written with the rows
  dt_dirty_ = true;
}

// The per-step outputs of the cross pairs; the lanes must be rebuilt.
void World::reset_cross_outputs() {
  const std::size_t nc = cj_.size();
  if (nc > std::numeric_limits<std::uint32_t>::max() || pj_.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error("too many pairs for 32-bit lane lists");
  cfn_.assign(nc, 0.0);
  cnx_.assign(nc, 0.0);
  cny_.assign(nc, 0.0);
  lanes_stale_ = true;
}

void World::set_lane_shares(std::vector<double> shares) {
  for (const double v : shares)
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument("lane shares must be > 0");
  lane_shares_ = std::move(shares);
  lanes_stale_ = true;
}

std::vector<std::size_t> World::lane_sizes() const {
  std::vector<std::size_t> out;
  for (const Lane& ln : lanes_) out.push_back(ln.b1 - ln.b0);
  return out;
}

// Splits the balls into `lanes` contiguous runs whose estimated costs follow the lanes' shares
// (the measured speeds of the threads that ran them, or set_lane_shares), and builds each
// lane's lists, history copies and exports.
void World::ensure_lanes(int lanes) {
  if (!lane_shares_.empty()) lanes = std::min(lanes, static_cast<int>(lane_shares_.size()));
  const auto T = static_cast<std::size_t>(lanes);
  if (!lanes_stale_ && lanes_.size() == T) return;
  const Profile::Scope timed(profile_, "lane split");
  constexpr double kBallWeight = 4.0;  // a ball's motion costs about four pair forces
  auto weight = [&](std::size_t b) {  // the estimated cost of ball b: its pairs and its motion
    return static_cast<double>(prow_[b + 1] - prow_[b] + crow_[b + 1] - crow_[b]) + kBallWeight;
  };
  const std::size_t n = size();
  // measured speed of the last lanes (weight per second), smoothed
  // (summed over the lanes' builds until 50 steps are timed: a falling deposit rebuilds its
  // lists every ~25 steps, and each build starts its lanes' clocks afresh)
  if (lane_speed_.size() == lanes_.size()) {
    lane_clock_.resize(lanes_.size());
    for (std::size_t L = 0; L < lanes_.size(); ++L) {
      LaneClock& c = lane_clock_[L];
      c.work += lanes_[L].weight * static_cast<double>(lanes_[L].steps);
      c.seconds += lanes_[L].seconds;
      c.steps += lanes_[L].steps;
      if (c.seconds > 0.0 && c.steps >= 50) {
        const double v = c.work / c.seconds;
        lane_speed_[L] = lane_speed_[L] > 0.0 ? 0.5 * (lane_speed_[L] + v) : v;
        c = LaneClock{};
      }
    }
  }
  if (lanes_.size() != T) {  // another lane count (the governor's): keep these speeds for its return
    if (lane_speed_saved_.size() <= std::max(T, lanes_.size())) lane_speed_saved_.resize(std::max(T, lanes_.size()) + 1);
    if (!lanes_.empty()) lane_speed_saved_[lanes_.size()] = lane_speed_;
    lane_clock_.clear();
    lane_speed_ = lane_speed_saved_[T].size() == T ? lane_speed_saved_[T] : std::vector<double>(T, 0.0);
  }
  std::vector<double> share(T, 1.0);
  if (!lane_shares_.empty()) {
    for (std::size_t L = 0; L < T; ++L) share[L] = lane_shares_[L];
  } else if (std::all_of(lane_speed_.begin(), lane_speed_.end(), [](double v) { return v > 0.0; })) {
    share = lane_speed_;
  }
  double share_sum = 0;
  for (const double v : share) share_sum += v;
  // cut the balls where the running cost reaches each lane's part
  double total = 0;
  for (std::size_t b = 0; b < n; ++b)
    total += weight(b);
  lanes_.assign(T, Lane{});
  {
    std::size_t b = 0;
    double run = 0, target = 0;
    for (std::size_t L = 0; L < T; ++L) {
      lanes_[L].b0 = b;
      target += total * share[L] / share_sum;
      if (L + 1 == T) b = n;
      while (b < n && run < target) {
        run += weight(b);
        ++b;
      }
      lanes_[L].b1 = b;
    }
  }
  std::vector<std::size_t> first(T);
  for (std::size_t L = 0; L < T; ++L) first[L] = lanes_[L].b0;
  auto lane_of = [&](std::size_t b) {
    return static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), b) - first.begin()) - 1;
  };
  std::vector<char> exported(n, 0);
  for (std::size_t L = 0; L < T; ++L) {
    Lane& ln = lanes_[L];
    ln.simd_end = ln.b1;
    for (std::size_t i = ln.b0; i < ln.b1; ++i) {
      for (std::size_t k = prow_[i]; k < prow_[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(pj_[k]);
        if (j < ln.b1) continue;
        ln.simd_end = std::min(ln.simd_end, i);
        Lane& other = lanes_[lane_of(j)];
        other.in.push_back(static_cast<std::uint32_t>(k));
        other.in_fs.push_back(pfs_[k]);
        if (rolling_) other.in_mr.push_back(pmr_[k]);
        exported[i] = exported[j] = 1;
      }
      ln.weight += weight(i);
    }
  }
  for (std::size_t k = 0; k < cj_.size(); ++k) {
    const auto i = static_cast<std::size_t>(ci_[k]), j = static_cast<std::size_t>(cj_[k]);
    const std::size_t li = lane_of(i), lj = lane_of(j);
    lanes_[li].cross.push_back(static_cast<std::uint32_t>(k));
    lanes_[li].cross_fs.push_back(cfs_[k]);
    if (rolling_) lanes_[li].cross_mr.push_back(cmr_[k]);
    if (lj != li) {
      lanes_[lj].cross.push_back(static_cast<std::uint32_t>(k));
      lanes_[lj].cross_fs.push_back(cfs_[k]);
      if (rolling_) lanes_[lj].cross_mr.push_back(cmr_[k]);
      exported[i] = exported[j] = 1;
    }
  }
  halo_slot_.assign(n, -1);
  halo_n_ = 0;
  for (std::size_t b = 0; b < n; ++b)
    if (exported[b]) {
      halo_slot_[b] = static_cast<int>(halo_n_++);
      lanes_[lane_of(b)].exports.push_back(static_cast<std::uint32_t>(b));
    }
  halo_.resize(2 * halo_n_);
  lanes_stale_ = false;
}

namespace {
// The Verlet criterion: the list has expired once a ball has moved more than skin/2, or a ball
// plus a wall more than the skin, since it was built (max_disp2: the largest squared ball
// displacement; wall_disp: each wall's).
bool list_expired(double max_disp2, const std::vector<double>& wall_disp, double skin) {
  double wmax = 0;
  for (const double d : wall_disp) wmax = std::max(wmax, d);
  const double dmax = std::sqrt(max_disp2);
  return 2.0 * dmax > skin || dmax + wmax > skin;
}
}  // namespace

void World::ensure_lists() {
  if (!lists_dirty_ && list_expired(max_disp2_, wall_disp_, settings_.skin)) lists_dirty_ = true;
  if (lists_dirty_) rebuild_lists();
  if (params_dirty_) refresh_pair_params();
}

std::vector<std::pair<std::size_t, std::size_t>> World::candidate_pairs() const {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  out.reserve(pj_.size() + cj_.size());
  for (std::size_t k = 0; k < pj_.size(); ++k)
    out.emplace_back(static_cast<std::size_t>(pi_[k]), static_cast<std::size_t>(pj_[k]));
  for (std::size_t k = 0; k < cj_.size(); ++k)
    out.emplace_back(static_cast<std::size_t>(ci_[k]), static_cast<std::size_t>(cj_[k]));
  return out;
}

std::vector<double> World::candidate_frictions() const {
  std::vector<double> out(pmu_.begin(), pmu_.end());
  out.insert(out.end(), cmu_.begin(), cmu_.end());
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> World::wall_candidates() const {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (wrow_.size() != size() + 1) return out;
  for (std::size_t i = 0; i < size(); ++i)
    for (std::size_t e = wrow_[i]; e < wrow_[i + 1]; ++e)
      out.emplace_back(i, static_cast<std::size_t>(wwall_[e]));
  return out;
}

// The friction (the smaller) of every candidate pair, cached because it changes only when the
// balls' does: a list build writes it with the rows, this refresh follows set_ball_friction.
// (The contact stiffness is computed in the kernel from the hot records.)
void World::refresh_pair_params() {
  const Profile::Scope timed(profile_, "pair parameters");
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

// Calls f(i, j, nx, ny, fn, fs, mr) for every ball-ball pair that touched at the last step,
// with the normal, forces and rolling moment that step used (internal pairs, then cross pairs).
template <class F>
void World::for_each_touching_pair(F&& f) const {
  const std::size_t n = size();
  if (prow_.size() != n + 1 || crow_.size() != n + 1 || pfn_.size() != pj_.size() ||
      cfn_.size() != cj_.size())
    return;
  for (std::size_t k = 0; k < pj_.size(); ++k)
    if (pfn_[k] > 0.0)
      f(static_cast<std::size_t>(pi_[k]), static_cast<std::size_t>(pj_[k]), pnx_[k], pny_[k], pfn_[k],
        pfs_[k], rolling_ ? pmr_[k] : 0.0);
  for (std::size_t k = 0; k < cj_.size(); ++k)
    if (cfn_[k] > 0.0)
      f(static_cast<std::size_t>(ci_[k]), static_cast<std::size_t>(cj_[k]), cnx_[k], cny_[k], cfn_[k],
        cfs_[k], rolling_ ? cmr_[k] : 0.0);
}

// Automatic step (PFC): per ball, sqrt(m / k_tran) and sqrt(I / k_rot) with the summed
// stiffness of its touching contacts (a ball with none uses its own kn, ks), the minimum over
// balls, times the safety factor.  Touching is decided from the geometry, so the step is right
// just after a rebuild too.  Each lane sums its balls' stiffnesses in the canonical order
// (internal pairs, then cross pairs, ascending) and the lanes' minima are combined with min,
// which is exact: the step does not depend on the lane or thread count.
double World::lane_dt_min(std::size_t lane, const Wall* walls) {
  const Lane& ln = lanes_[lane];
  double* __restrict KT = kt_.data();
  double* __restrict KR = kr_.data();
  double* __restrict KM = km_.data();  // rolling stiffness, N m/rad (rolling_ only)
  for (std::size_t i = ln.b0; i < ln.b1; ++i) KT[i] = KR[i] = 0.0;
  if (rolling_)
    for (std::size_t i = ln.b0; i < ln.b1; ++i) KM[i] = 0.0;
  const bool roll_pairs = mu_r_ > 0.0;
  const bool avx2 = kind_ == kernel::Kind::avx2;
  // The pairs' stiffnesses (0 where they do not touch) a chunk at a time, from the hot records
  // (the same values as the flat arrays), then added to the lane's balls in pair order.
  constexpr std::size_t kChunk = 256;
  double kn[kChunk], ks[kChunk], kr[kChunk];
  auto add = [&](const int* I, const int* J, const unsigned* list, std::size_t k0, std::size_t count) {
    for (std::size_t c = 0; c < count; c += kChunk) {
      const std::size_t n = std::min(kChunk, count - c);
      const unsigned* l = list ? list + c : nullptr;
      (avx2 ? kernel::pair_stiffness_avx2 : kernel::pair_stiffness_scalar)(
          hot_.data(), I, J, l, k0 + c, n, kn, ks, roll_pairs ? kr : nullptr);
      auto credit = [&](int ball, std::size_t q) {  // a lane sums only the balls it owns
        const auto b = static_cast<std::size_t>(ball);
        if (b < ln.b0 || b >= ln.b1) return;
        KT[b] += kn[q], KR[b] += ks[q];
        if (roll_pairs) KM[b] += kr[q];
      };
      for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = l ? l[q] : k0 + c + q;
        credit(I[k], q), credit(J[k], q);
      }
    }
  };
  // the canonical order: internal pairs by index (lower lanes' rows first), then cross pairs
  add(pi_.data(), pj_.data(), ln.in.data(), 0, ln.in.size());
  add(pi_.data(), pj_.data(), nullptr, prow_[ln.b0], prow_[ln.b1] - prow_[ln.b0]);
  add(ci_.data(), cj_.data(), ln.cross.data(), 0, ln.cross.size());
  // the walls a ball touches, after its pairs
  for (std::size_t i = ln.b0; i < ln.b1; ++i) {
    const std::size_t nw = wrow_[i + 1] - wrow_[i];
    if (nw == 0 || inv_m_[i] == 0.0) continue;
    const WallScratch ws(walls, wwall_.data() + wrow_[i], nw, x_[i], y_[i], r_[i]);
    for (std::size_t q = 0; q < nw; ++q) {
      if (!ws.live[q] || !(ws.g[q].d2 < r_[i] * r_[i])) continue;
      const Wall& wl = walls[wwall_[wrow_[i] + q]];
      KT[i] += law::series(kn_[i], wl.kn);
      KR[i] += law::series(ks_[i], wl.ks);
      if (wl.mu_r > 0.0) KM[i] += law::rolling_stiffness(law::series(ks_[i], wl.ks), r_[i]);
    }
  }
  // the smallest squared step (a square root is monotonic and correctly rounded, so the square
  // root of the minimum is the minimum of law::critical_step, bit for bit)
  const kernel::BallSteps b{.m = m_.data(), .inv_m = inv_m_.data(), .inv_i = inv_i_.data(),
                            .r = r_.data(), .kn = kn_.data(), .ks = ks_.data(), .kt = KT, .kr = KR,
                            .km = rolling_ ? KM : nullptr};
  const double q_min = avx2 ? kernel::min_step_squared_avx2(b, ln.b0, ln.b1)
                            : kernel::min_step_squared_scalar(b, ln.b0, ln.b1);
  return std::sqrt(q_min);  // = min over balls of law::critical_step
}

// The time step from the lanes' minima (min is exact: any lane count gives the same step).
double World::dt_from_lanes(double safety, const Slot* minima, std::size_t lanes) {
  double dtmin = std::numeric_limits<double>::infinity();
  for (std::size_t L = 0; L < lanes; ++L) dtmin = std::min(dtmin, minima[L].v);
  return std::isfinite(dtmin) ? safety * dtmin : 1e-6;
}

void World::refresh_dt() {
  ensure_lists();
  ensure_hot();  // lane_dt_min reads them
  ensure_lanes(nthreads());
  const Profile::Scope timed(profile_, "time-step refresh");
  const std::size_t T = lanes_.size();
  kt_.resize(size());
  kr_.resize(size());
  if (rolling_) km_.resize(size());
  slots_.assign(T, Slot{});
#pragma omp parallel num_threads(static_cast<int>(T))
  for (auto L = static_cast<std::size_t>(omp_get_thread_num()); L < T;
       L += static_cast<std::size_t>(omp_get_num_threads()))
    slots_[L].v = lane_dt_min(L, walls_.data());
  dt_ = dt_from_lanes(settings_.dt_safety, slots_.data(), T);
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
// balls that it alone writes: every pair force on them (a pair across two lanes is computed by
// both, identically) and their motion.  A lane reads another lane's balls only through the
// halo, the copy published at the end of the previous step, so the threads meet at one
// barrier per step.  They stay in one parallel region until the Verlet list must be rebuilt
// (every ~100 steps) or the lanes rebalanced; the rebuild decision, the time-step refresh and
// the wall motion are computed by every thread from the same data, so all reach the same
// result without talking.

// Forces and motion of one lane's balls for one step; returns the lane's largest squared
// displacement since the last list build.
double World::lane_step(std::size_t lane, double h, double gy, bool record, int parity,
                        const Wall* walls, const Group* groups, double* pairs_done_at) {
  Lane& ln = lanes_[lane];
  kernel::Hot* __restrict HOT = hot_.data();
  kernel::Acc* __restrict ACC = acc_.data();
  // Only the last step of a call records the internal pairs' normal forces and normals
  // (reporting reads them between calls): the other steps save that memory traffic.
  const kernel::PairList internal{pi_.data(),  pj_.data(),  pmu_.data(), pfs_.data(),
                                  record ? pfn_.data() : nullptr, pnx_.data(), pny_.data(),
                                  mu_r_, pmr_.data()};
  const kernel::PairList cross{ci_.data(),  cj_.data(),  cmu_.data(), cfs_.data(),
                               cfn_.data(), cnx_.data(), cny_.data(), mu_r_, cmr_.data()};
  const kernel::Owned own{HOT, halo_.data() + static_cast<std::size_t>(parity) * halo_n_,
                          halo_slot_.data(), ACC, ln.b0, ln.b1};
  // Each ball sums its pairs in the canonical order, whatever the lanes: internal pairs by
  // index (those of lower lanes' rows, then its lane's rows), then cross pairs by index.
  // (The accumulators were zeroed by the ball loop of the previous step.)
  const bool avx2 = kind_ == kernel::Kind::avx2;
  const auto owned = avx2 ? kernel::accumulate_owned_avx2 : kernel::accumulate_owned_scalar;
  owned(own, internal, ln.in.data(), 0, ln.in.size(), ln.in_fs.data(), ln.in_mr.data(), h);
  const std::size_t k0 = prow_[ln.b0], k1 = prow_[ln.simd_end], k2 = prow_[ln.b1];
  if (avx2)
    kernel::accumulate_pairs_avx2(HOT, ACC, internal, k0, k1, h);
  else
    kernel::accumulate_pairs_scalar(HOT, ACC, internal, k0, k1, h);
  owned(own, internal, nullptr, k1, k2 - k1, nullptr, nullptr, h);
  owned(own, cross, ln.cross.data(), 0, ln.cross.size(), ln.cross_fs.data(), ln.cross_mr.data(), h);
  if (pairs_done_at) *pairs_done_at = omp_get_wtime();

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
  for (std::size_t i = ln.b0; i < ln.b1; ++i) {
    double fx = ACC[i].fx, fy = ACC[i].fy, tq = ACC[i].tq;
    ACC[i] = kernel::Acc{0.0, 0.0, 0.0, 0.0};  // ready for the next step
    if (const std::size_t nw = WROW[i + 1] - WROW[i]; nw > 0) {
      const WallScratch ws(walls, wwall_.data() + WROW[i], nw, XW[i], YW[i], R[i]);
      for (std::size_t q = 0; q < nw; ++q) {
        const std::size_t e = WROW[i] + q;
        if (!ws.live[q]) {  // a point of the boundary another contact already counts
          wfs_[e] = wfn_[e] = wfx_[e] = wfy_[e] = 0.0;
          if (rolling_) wmr_[e] = 0.0;
          continue;
        }
        const Wall& wl = walls[wwall_[e]];
        double wvx = 0, wvy = 0;
        if (wl.group >= 0) {
          wvx = groups[wl.group].vx;
          wvy = groups[wl.group].vy;
        }
        const kernel::WallForce f =
            kernel::wall_force(ws.g[q], wl, XW[i], YW[i], R[i], VX[i], VY[i], W[i], kn_[i],
                               ks_[i], mu_[i], wvx, wvy, wfs_[e], rolling_ ? wmr_[e] : 0.0, h);
        wfs_[e] = f.fs;
        if (rolling_) wmr_[e] = f.mr;
        wfn_[e] = f.fn;
        wfx_[e] = f.fx;
        wfy_[e] = f.fy;
        fx += f.fx;
        fy += f.fy;
        tq += f.tq;
      }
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
  for (const std::uint32_t b : ln.exports) next[halo_slot_[b]] = HOT[b];
  return maxd2;
}

// Runs up to nsteps steps at time step h, until a list rebuild is due or the lanes should be
// rebalanced; returns the steps done (at least 1).
long World::advance(long nsteps, double h) {
  // (at least one step: its barrier is what keeps thread 0's write-back of the walls below
  // from racing the other threads' copies of them)
  if (nsteps < 1) throw std::logic_error("World::advance: at least one step");
  const std::size_t T = lanes_.size();
  constexpr long kRebalanceSteps = 1000;  // the lanes follow the threads' speed at least this often
  if (T > 1) nsteps = std::min(nsteps, kRebalanceSteps);
  // the halo the first step reads: the current records
  for (const Lane& ln : lanes_)
    for (const std::uint32_t b : ln.exports) halo_[halo_slot_[b]] = hot_[b];
  slots_.assign(3 * T, Slot{});  // max displacement (two step parities), time-step minimum
  kt_.resize(size());
  kr_.resize(size());
  if (rolling_) km_.resize(size());
  const double gy = -settings_.g_level * settings_.g0;
  const double skin = settings_.skin;
  const bool fixed = settings_.fixed_dt > 0;
  long done = 0;
  // --profile: each thread's time in the parts of a step; the rest of the region is waiting
  struct alignas(64) ThreadTimes { double pairs = 0, motion = 0, dt = 0; long dt_refreshes = 0; };
  const bool prof = profile_ != nullptr;
  std::vector<ThreadTimes> times(prof ? T : 0);
  const double region_t0 = prof ? omp_get_wtime() : 0.0;
  // waiting that sleeps after a short spin (engine/threads.h); OpenMP's own when the team is
  // smaller than asked
  SpinSleepBarrier barrier(static_cast<int>(T));
#pragma omp parallel num_threads(static_cast<int>(T))
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nth = static_cast<std::size_t>(omp_get_num_threads());
    auto sync = [&] {
      if (nth == T) {
        barrier.arrive_and_wait();
      } else {
#pragma omp barrier
      }
    };
    // Every thread moves its own copy of the walls, identically: nothing shared is written
    // outside the lanes, so the rebuild decision needs no extra barrier.  (Copied here, by the
    // thread itself: copies made side by side by one thread share cache lines, written by
    // every thread at every step.)
    std::vector<Wall> wl = walls_;
    std::vector<Group> gr = groups_;
    std::vector<double> wd = wall_disp_;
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
        if (list_expired(max_slot(s - 1), wd, skin)) break;
        if (!fixed && age >= settings_.dt_refresh_steps) {
          const double a = prof ? omp_get_wtime() : 0.0;
          for (std::size_t L = t; L < T; L += nth) slots_[2 * T + L].v = lane_dt_min(L, wl.data());
          if (prof) times[t].dt += omp_get_wtime() - a, ++times[t].dt_refreshes;
          sync();
          step_h = dt_from_lanes(settings_.dt_safety, slots_.data() + 2 * T, T);
          age = 0;
        }
      }
      const bool record = s + 1 == nsteps;
      for (std::size_t L = t; L < T; L += nth) {
        const double t0 = omp_get_wtime();
        double mid = t0;
        slots_[static_cast<std::size_t>(s & 1) * T + L].v = lane_step(
            L, step_h, gy, record, static_cast<int>(s & 1), wl.data(), gr.data(), prof ? &mid : nullptr);
        const double t1 = omp_get_wtime();
        lanes_[L].seconds += t1 - t0;  // (timing steers the split only)
        ++lanes_[L].steps;
        if (prof) times[t].pairs += mid - t0, times[t].motion += t1 - mid;
      }
      // rigid wall groups translate with their prescribed velocity
      for (std::size_t w = 0; w < wl.size(); ++w) {
        Wall& x = wl[w];
        const int ga = x.end_a_group == kEndFollowsWall ? x.group : x.end_a_group;
        if (x.group < 0 && ga < 0) continue;
        double da = 0, db = 0;
        if (ga >= 0) {
          const Group& g = gr[static_cast<std::size_t>(ga)];
          const double ddx = g.vx * step_h, ddy = g.vy * step_h;
          x.ax += ddx;
          x.ay += ddy;
          da = std::hypot(ddx, ddy);
        }
        if (x.group >= 0) {
          const Group& g = gr[static_cast<std::size_t>(x.group)];
          const double ddx = g.vx * step_h, ddy = g.vy * step_h;
          x.bx += ddx;
          x.by += ddy;
          db = std::hypot(ddx, ddy);
        }
        wd[w] += std::max(da, db);  // no point of the wall moved farther
      }
      for (Group& g : gr) {
        g.dx += g.vx * step_h;
        g.dy += g.vy * step_h;
      }
      clock += step_h;
      ++age;
      sync();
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
  if (prof) {
    const double wall = omp_get_wtime() - region_t0;
    ThreadTimes mean;
    for (const ThreadTimes& x : times) mean.pairs += x.pairs, mean.motion += x.motion, mean.dt += x.dt;
    const double nt = static_cast<double>(T);
    profile_->add("pair forces", mean.pairs / nt, done);
    profile_->add("motion, walls, gravity", mean.motion / nt, done);
    profile_->add("time-step refresh", mean.dt / nt, times[0].dt_refreshes);
    profile_->add("barriers, region start", wall - (mean.pairs + mean.motion + mean.dt) / nt);
    profile_->count("steps", done);
  }
  // rebalance on the measured speeds, once they are worth a decision
  if (T > 1 && lane_shares_.empty() && lanes_[0].steps >= kRebalanceSteps / 4) lanes_stale_ = true;
  return done;
}

void World::step(long nsteps) {
  if (governor_.max_threads() != max_threads()) governor_ = ThreadGovernor(max_threads());
  long done = 0;
  while (done < nsteps) {
    const bool governed_now = governed();
    double t0 = governed_now ? omp_get_wtime() : 0.0;
    ensure_lists();
    const double h = dt();
    ensure_hot();
    ensure_lanes(nthreads());
    // The first build of this object (lists, caches and lanes from nothing: about 80 steps' time on
    // a 30 000-disk bed) belongs to no thread count.  Timed, it made the first chunk on all
    // threads look a quarter slower than it was, and the first probe of fewer threads won.
    if (!built_once_) {
      built_once_ = true;
      if (governed_now) t0 = omp_get_wtime();
    }
    const long chunk = governed_now ? std::min(nsteps - done, governor_.steps_left()) : nsteps - done;
    const long d = advance(chunk, h);
    done += d;
    if (governed_now) governor_.report(d, omp_get_wtime() - t0);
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
  for_each_touching_pair([&](std::size_t, std::size_t, double, double, double fn, double fs, double) {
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
                             double fs, double mr) {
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
    c.mr = mr;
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
      c.mr = rolling_ ? wmr_[e] : 0.0;
      out.push_back(c);
    }
  return out;
}

namespace {
// The world state's signature and format: "SCRW" was format 1 (walls two-sided, copied as
// raw structs); format 2 adds Wall::side, written field by field.  Format 3 is format 2 and a
// rolling-resistance section after it; a world without rolling resistance is still written as
// format 2, byte for byte as before rolling resistance existed.
constexpr std::uint32_t kStateMagicV1 = 0x53435257;
constexpr std::uint32_t kStateMagic = 0x32575243;         // "CRW2"
constexpr std::uint32_t kStateMagicRolling = 0x33575243;  // "CRW3"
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
// Walls field by field: a struct's padding bytes must not reach the file.
void put_walls(std::ostream& o, const std::vector<Wall>& v) {
  put(o, static_cast<std::uint64_t>(v.size()));
  for (const Wall& w : v) {
    put(o, w.ax), put(o, w.ay), put(o, w.bx), put(o, w.by), put(o, w.kn), put(o, w.ks);
    put(o, w.mu), put(o, w.group), put(o, w.label), put(o, w.side), put(o, w.end_a_group);
  }
}
void get_walls(std::istream& in, std::vector<Wall>& v) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > (1u << 20)) throw std::runtime_error("world state has an implausible wall count");
  v.clear();  // grown as the walls arrive: a corrupt count must not allocate before the bytes
  for (std::uint64_t k = 0; k < n; ++k) {
    Wall& w = v.emplace_back();
    get(in, w.ax), get(in, w.ay), get(in, w.bx), get(in, w.by), get(in, w.kn), get(in, w.ks);
    get(in, w.mu), get(in, w.group), get(in, w.label), get(in, w.side), get(in, w.end_a_group);
    try {
      check_wall(w);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("world state has a bad wall: ") + e.what());
    }
  }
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
  for (const Wall& w : walls_) {  // field by field (no padding bytes); side only when set, so
    f.bytes(&w.ax, 7 * sizeof(double));  // a world of two-sided walls hashes as before it existed
    f.bytes(&w.group, sizeof w.group), f.bytes(&w.label, sizeof w.label);
    const char side_tag = 'S', end_tag = 'E';  // tagged: the two never hash alike
    if (w.side != 0) f.bytes(&side_tag, 1), f.bytes(&w.side, sizeof w.side);
    if (w.end_a_group != kEndFollowsWall) f.bytes(&end_tag, 1), f.bytes(&w.end_a_group, sizeof w.end_a_group);
  }
  if (rolling_) {  // tagged, and only with rolling resistance: without it, the hash of before
    const char rolling_tag = 'R';
    f.bytes(&rolling_tag, 1), f.bytes(&mu_r_, sizeof mu_r_);
    for (const Wall& w : walls_) f.bytes(&w.mu_r, sizeof w.mu_r);
    f.vec(pmr_), f.vec(cmr_), f.vec(wmr_);
  }
  f.bytes(&time_, sizeof time_);
  return f.h;
}

void World::save_state(std::ostream& o) const {
  put(o, rolling_ ? kStateMagicRolling : kStateMagic);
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
  put_walls(o, walls_);
  put_vec(o, groups_);
  if (rolling_) {
    put(o, mu_r_);
    for (const Wall& w : walls_) put(o, w.mu_r);
    put_vec(o, pmr_), put_vec(o, cmr_), put_vec(o, wmr_);
  }
}

void World::load_state(std::istream& in) {
  std::uint32_t magic = 0;
  get(in, magic);
  if (magic == kStateMagicV1)
    throw std::runtime_error(
        "world state of an older scarp (format 1, before one-sided walls and shared wall "
        "corners): rerun the stage that wrote it");
  if (magic != kStateMagic && magic != kStateMagicRolling)
    throw std::runtime_error("not a scarp world state");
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
  get_walls(in, w.walls_);
  get_vec(in, w.groups_, L);
  if (magic == kStateMagicRolling) {
    get(in, w.mu_r_);
    for (Wall& wl : w.walls_) get(in, wl.mu_r);
    bool on = w.mu_r_ > 0.0;
    for (const Wall& wl : w.walls_) {
      if (!(wl.mu_r >= 0.0) || !std::isfinite(wl.mu_r))
        throw std::runtime_error("world state has a bad wall rolling friction");
      on = on || wl.mu_r > 0.0;
    }
    if (!(w.mu_r_ >= 0.0) || !std::isfinite(w.mu_r_) || !on)
      throw std::runtime_error("world state has a bad rolling friction");
    get_vec(in, w.pmr_, L), get_vec(in, w.cmr_, L), get_vec(in, w.wmr_, L);
    if (w.pmr_.size() != w.pj_.size() || w.cmr_.size() != w.cj_.size() ||
        w.wmr_.size() != w.wwall_.size())
      throw std::runtime_error("world state arrays are inconsistent");
    w.rolling_ = true;
  }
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
    for (const int g : {wl.group, wl.end_a_group})
      if (g >= 0 && static_cast<std::size_t>(g) >= w.groups_.size())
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
