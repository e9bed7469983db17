// The analysis layer in one include (namespace scarp::analysis): pure, deterministic functions
// on plain data.  See each header for its formulas, conventions and decisions.
#pragma once

#include "analysis/bulk.h"              // solid fraction, unit weight, coordination, inertial no.
#include "analysis/calibration.h"       // Eqs. 1, 5-10, 13: K0, nu, Kn/Ks, moduli
#include "analysis/consolidation.h"     // settlements, Eq. 2 and its fit, curve errors, moduli
#include "analysis/curvature.h"         // local quadratic smoothing, curvature, hinges
#include "analysis/distortion_zone.h"   // shear band bounds, width, dip; outcrop throw
#include "analysis/geometry.h"          // Circle, Rect
#include "analysis/markers.h"           // marker-layer shapes, points and displacements
#include "analysis/profile.h"           // sampled profiles, gaps, interpolation, line fits
#include "analysis/strain.h"            // per-disk best-fit strain (Falk-Langer)
#include "analysis/stress.h"            // Love-Weber / PFC measurement-circle stress, profiles
#include "analysis/surface.h"           // laser-scanner surface scan, dy(x), prototype scale
#include "analysis/surface_metrics.h"   // plateau, scarp, slopes, deformation zone, strain
