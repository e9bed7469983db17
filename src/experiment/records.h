// Field tables (io/record.h) of the engine's and the analyses' types that stage records hold.
// Each stage describes its own Progress and Result records beside its code; the parts they
// share are described here, once.
#pragma once

#include "analysis/consolidation.h"
#include "analysis/stress.h"
#include "engine/stiffness.h"
#include "io/record.h"

template <>
struct scarp::record::Fields<scarp::DepthStiffness> {
  static constexpr const char* name = "depth-stiffness";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("kn0", r.kn0);
    f("exponent", r.exponent);
    f("kn_over_ks", r.kn_over_ks);
    f("reference_depth", r.reference_depth);
    f("depth_floor", r.depth_floor);
    f("column_width", r.column_width);
    f("stress_dependent", r.stress_dependent);
  }
};

template <>
struct scarp::record::Fields<scarp::analysis::StressSample> {
  static constexpr const char* name = "stress-sample";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("y_m", r.y_m);
    f("depth_m", r.depth_m);
    f("sigma_v_kPa", r.sigma_v_kPa);
    f("sigma_h_kPa", r.sigma_h_kPa);
    f("tau_kPa", r.tau_kPa);
    f("K0", r.K0);
    f("geostatic_kPa", r.geostatic_kPa);
    f("contacts", r.contacts);
  }
};

template <>
struct scarp::record::Fields<scarp::analysis::PowerLawFit> {
  static constexpr const char* name = "power-law-fit";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("ok", r.ok);
    f("B_kPa", r.B_kPa);
    f("m", r.m);
    f("rms_kPa", r.rms_kPa);
  }
};

template <>
struct scarp::record::Fields<scarp::analysis::CurveError> {
  static constexpr const char* name = "curve-error";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("points", r.points);
    f("rms_m", r.rms_m);
    f("rms_mm", r.rms_mm);
    f("relative", r.relative);
    f("max_abs_m", r.max_abs_m);
  }
};
