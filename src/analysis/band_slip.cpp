#include "analysis/band_slip.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace scarp::analysis {

namespace {

double median_abs_deviation(const std::vector<double>& v, double about) {
  std::vector<double> d;
  d.reserve(v.size());
  for (const double e : v) d.push_back(std::fabs(e - about));
  return median(d);  // profile.h
}

}  // namespace

std::vector<double> isotonic_fit(Values u, bool decreasing) {
  // pool adjacent violators on +-u (non-decreasing), blocks of (sum, count)
  const double sign = decreasing ? -1.0 : 1.0;
  std::vector<double> sum;
  std::vector<std::size_t> count;
  for (const double e : u) {
    sum.push_back(sign * e);
    count.push_back(1);
    while (sum.size() > 1) {
      const std::size_t k = sum.size() - 1;
      if (sum[k - 1] * static_cast<double>(count[k]) <= sum[k] * static_cast<double>(count[k - 1])) break;
      sum[k - 1] += sum[k], count[k - 1] += count[k];
      sum.pop_back(), count.pop_back();
    }
  }
  std::vector<double> f;
  f.reserve(u.size());
  for (std::size_t b = 0; b < sum.size(); ++b)
    f.insert(f.end(), count[b], sign * sum[b] / static_cast<double>(count[b]));
  return f;
}

double monotone_crossing(Values s, Values f, double level, bool falling) {
  if (s.size() != f.size() || f.empty()) return kNaN;
  auto beyond = [&](double v) { return falling ? v <= level : v >= level; };
  if (beyond(f.front())) return kNaN;
  for (std::size_t i = 1; i < f.size(); ++i)
    if (beyond(f[i])) {
      const double t = (level - f[i - 1]) / (f[i] - f[i - 1]);
      return s[i - 1] + t * (s[i] - s[i - 1]);
    }
  return kNaN;
}

BandFromSlip band_from_slip(Values x0, Values y0, Values x1, Values y1, const BandFromStrain& centreline,
                            const SlipZoneOptions& o) {
  const std::size_t n = x0.size();
  if (y0.size() != n || x1.size() != n || y1.size() != n)
    throw std::invalid_argument("band_from_slip: the coordinates differ in size");
  if (!(o.slab_m > 0) || !(o.half_window_m > 0) || !(o.end_fraction > 0 && o.end_fraction < 0.5) ||
      !(o.min_slip_to_spread >= 0) || o.min_end_disks < 1 || !(o.min_slip_m >= 0) || !(o.max_strip_drift > 0))
    throw std::invalid_argument("band_from_slip: bad options");
  const double W = o.half_window_m, inner = (1.0 - o.end_fraction) * W;
  BandFromSlip out;
  out.half_window_m = W;
  out.end_fraction = o.end_fraction;
  for (const BandSlice& cs : centreline.slices) {
    SlipZoneSlice q;
    q.elevation_m = cs.elevation_m;
    q.dip_deg = cs.dip_deg;
    if (!std::isfinite(cs.centre_x_m) || !(cs.dip_deg > 0.0 && cs.dip_deg < 90.0)) {
      q.not_measured = "no centreline here from the strain field" +
                       (cs.not_measured.empty() ? std::string() : " (" + cs.not_measured + ")");
      out.slices.push_back(q);
      continue;
    }
    // s perpendicular to the centreline, u along it (the unit vector (b, 1) / |(b, 1)|)
    const double b = 1.0 / std::tan(deg_to_rad(cs.dip_deg)), norm = std::sqrt(1.0 + b * b);
    struct Sample {
      double s, u;
      std::size_t i;
    };
    std::vector<Sample> in;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(std::fabs(y1[i] - cs.elevation_m) <= 0.5 * o.slab_m) || !(x1[i] >= o.x_min_m && x1[i] <= o.x_max_m))
        continue;
      const double s = (x1[i] - cs.centre_x_m - b * (y1[i] - cs.elevation_m)) / norm;
      const double u = ((x1[i] - x0[i]) * b + (y1[i] - y0[i])) / norm;
      if (std::fabs(s) <= W && std::isfinite(u)) in.push_back({s, u, i});
    }
    std::sort(in.begin(), in.end(), [](const Sample& a, const Sample& c) { return a.s < c.s || (a.s == c.s && a.i < c.i); });
    q.disks = in.size();
    std::vector<double> hw, fw;  // the outer strips: hanging wall at s < 0 (x < centre)
    for (const Sample& e : in) {
      if (e.s <= -inner) hw.push_back(e.u);
      if (e.s >= inner) fw.push_back(e.u);
    }
    if (hw.size() < o.min_end_disks || fw.size() < o.min_end_disks) {
      q.not_measured = "fewer than " + std::to_string(o.min_end_disks) + " disks in the window's " +
                       (hw.size() < o.min_end_disks ? "hanging-wall" : "footwall") +
                       " strip (it leaves the bed, the block or the x range)";
      out.slices.push_back(q);
      continue;
    }
    const double u_hw = median(hw), u_fw = median(fw);
    q.hanging_wall_level_m = u_hw, q.footwall_level_m = u_fw;
    const double spread = median_abs_deviation(hw, u_hw) + median_abs_deviation(fw, u_fw);
    q.slip_m = u_hw - u_fw;
    if (!(std::fabs(q.slip_m) > o.min_slip_to_spread * spread) || !(std::fabs(q.slip_m) > o.min_slip_m)) {
      q.not_measured = "the slip across the window is not larger than " + std::to_string(o.min_slip_to_spread) +
                       " times the spread of its two sides (nor than " + std::to_string(o.min_slip_m * 1e3) + " mm)";
      out.slices.push_back(q);
      continue;
    }
    std::vector<double> s, u;
    for (const Sample& e : in) s.push_back(e.s), u.push_back(e.u);
    std::vector<double> f = isotonic_fit(u, q.slip_m > 0);
    auto at = [&](double frac) { return monotone_crossing(s, f, u_hw - frac * q.slip_m, q.slip_m > 0); };
    const double s10 = at(0.1), s25 = at(0.25), s50 = at(0.5), s75 = at(0.75), s90 = at(0.9);
    if (!std::isfinite(s10) || !std::isfinite(s90) || !std::isfinite(s25) || !std::isfinite(s75)) {
      q.not_measured = "the monotone profile does not reach the 10 % and 90 % levels inside the window";
      out.slices.push_back(q);
      continue;
    }
    // the levels must be plateaus: neither crossing inside a strip, and the monotone fit nearly
    // flat across each strip (else the levels are the zone's own tail and the zone is cut short)
    double drift = 0;
    {
      std::size_t first_fw = s.size(), last_hw = 0;
      for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k] <= -inner) last_hw = k;
        if (s[k] >= inner && first_fw == s.size()) first_fw = k;
      }
      drift = std::max(std::fabs(f[0] - f[last_hw]), std::fabs(f[first_fw] - f.back())) / std::fabs(q.slip_m);
    }
    if (s10 <= -inner || s90 >= inner || drift > o.max_strip_drift) {
      q.not_measured = "the zone reaches the window's outer strips (the monotone fit changes by " +
                       std::to_string(100.0 * drift) + " % of the slip across one): its levels would be its own tail";
      out.slices.push_back(q);
      continue;
    }
    q.thickness_m = s90 - s10;
    q.core_thickness_m = s75 - s25;
    q.centre_x_m = cs.centre_x_m + s50 * norm;
    q.s10_m = s10, q.s90_m = s90;
    q.profile_s_m = std::move(s), q.profile_u_m = std::move(u), q.profile_fit_m = std::move(f);
    out.slices.push_back(std::move(q));
  }
  double st = 0, sc = 0;
  for (const SlipZoneSlice& q : out.slices)
    if (std::isfinite(q.thickness_m)) st += q.thickness_m, sc += q.core_thickness_m, ++out.measured;
  if (out.measured) {
    out.mean_thickness_m = st / static_cast<double>(out.measured);
    out.mean_core_thickness_m = sc / static_cast<double>(out.measured);
  }
  return out;
}

}  // namespace scarp::analysis
