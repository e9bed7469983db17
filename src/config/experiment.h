// The experiment description: everything a study needs, with defaults equal to the reference
// study's values (../shared/reference/MODEL.md).  Filled from a TOML file by
// load_experiment() (config/experiment_toml.cpp), which validates every key; the keys and
// their units are documented in docs/experiment-file.md.  Engine units: SI.
#pragma once

#include <string>
#include <vector>

namespace scarp {

struct SpecimenConfig {            // [specimen]  (MODEL.md sections 3, 4, 6)
  double box_left_m = -0.150;      // wall 4 (hanging-wall end) x
  double box_right_m = 0.850;      // wall 3 (footwall end) x
  double height_m = 0.200;         // bed thickness after trimming, H
  std::vector<double> radii_m = {1.49e-3, 1.05e-3, 0.74e-3};
  std::vector<double> count_fractions = {0.766, 0.078, 0.156};
  int layers = 50;                 // pluviation layers
  double layer_thickness_m = 0.020;
  int disks_per_layer = 1578;
  double density_kg_m3 = 1850.0;   // disk density rho
  double target_unit_weight_kN_m3 = 0.0;  // > 0: derive rho from this and the solid fraction
  // [decision] frictionless deposition: the paper's 28 759 disks in 1000 x 200 mm imply a solid
  // fraction of 0.846, which a bed settled with mu = 0.73 cannot reach (about 0.78); the working
  // friction is restored after trimming, before the second settling.
  double deposition_friction = 0.0;       // disk-disk friction while settling (lower = denser)
  // Local damping while the deposited layers fall and settle (the paper's 0.7 throughout by
  // default).  Under 0.7 the loose layers sediment like a viscous suspension (~0.1 m/s, several
  // simulated seconds for the 1 m stack); a low value lets them fall freely and land in a
  // fraction of that.  contact.local_damping is restored after trimming.
  double deposition_damping = 0.7;
  double settle_ratio = 0.01;             // "equilibrium": unbalanced-force ratio below this
  long settle_max_steps = 2000000;        // give up (an error) after this many steps
  double marker_spacing_m = 0.020;        // marker layers at 20, 40, ..., 200 mm
  double marker_thickness_m = 0.004;      // disks whose centre is within +-half of it are tagged
  unsigned long seed = 20100817;
};

struct ContactConfig {             // [contact]  (MODEL.md section 4, Table 2)
  double kn0_N_m = 0.5e7;          // Kn0 of Eq. 13
  double stiffness_exponent = 0.4; // m of Eq. 13
  double kn_over_ks = 3.0;         // ball kn / ks
  double reference_depth_m = 0.010;     // sigma_v0' is the overburden at this depth at 1 g
  double depth_floor_m = 2.98e-3;       // D >= this (D50) for balls at the surface
  bool stress_dependent = true;         // false: kn = Kn0 everywhere
  double stiffness_refresh_s = 0.0;     // 0 = automatic (every 200 steps)
  double surface_bin_m = 0.0;           // 0 = automatic (largest diameter)
  double wall_kn_N_m = 6.0e12;
  double wall_ks_N_m = 6.0e12;
  double friction = 0.73;               // disk-disk (36 deg)
  double wall_friction = 0.0;
  double rolling_friction = 0.0;        // disk-disk rolling resistance mu_r (0: none)
  double wall_rolling_friction = 0.0;   // disk-wall rolling resistance
  double local_damping = 0.7;
  double dt_safety = 0.8;
};

struct ConsolidationConfig {       // [consolidation]  (MODEL.md section 7)
  std::vector<double> g_levels = {1, 10, 20, 30, 40, 50, 60, 70, 80};
  double central_fraction = 0.6;   // settlement = mean over this central part of the bed width
  double measure_radius_m = 0.015; // stress measurement circles
  int profile_points = 9;          // stress-profile depths
  int profile_columns = 5;         // circles side by side (one diameter apart) averaged per depth
  // [decision] a level is in equilibrium when the ratio is below specimen.settle_ratio AND the
  // central surface moved less than rest_tol_m over the last rest_window_s: in a deep bed the
  // extra weight of a 10 g step is only ~1 % of the mean contact force, so the ratio alone is
  // met a few hundred steps after the step, long before the bed has compressed.
  double rest_window_s = 0.005;    // 0 = the ratio alone (the paper's criterion)
  double rest_tol_m = 1e-6;
};

struct CalibrationConfig {         // [calibration]  (MODEL.md section 7, Figs. 15-16)
  double B_kPa = 4631.0;           // Eq. 2
  double m = 0.4;
  double phi_deg = 41.0;           // for the analytic K0 (Eqs. 5-9)
  std::vector<double> kn0_grid_N_m = {0.4e7, 0.5e7, 0.6e7, 0.7e7};
  std::vector<double> m_grid = {0.3, 0.4, 0.45, 0.5};
  double m_for_kn0_sweep = 0.4;
  double kn0_for_m_sweep = 0.5e7;
  std::string measured_csv;        // optional: g_level, settlement_mm (fit B and m from it)
  double column_width_m = 0.0;     // > 0: calibrate on a periodic-free narrow column this wide
  bool enabled = false;            // part of `scarp run`?
  // the strength part (scarp calibrate, issue 11): biaxial tests over the grid of
  // strength_friction_grid x strength_rolling_friction_grid, the point nearest phi_deg and
  // target_dilation_deg picked (analysis/strength_calibration.h); none when the grid is empty
  std::vector<double> strength_rolling_friction_grid;  // contact.rolling_friction values
  std::vector<double> strength_friction_grid;          // contact.friction values; empty: contact's
  std::vector<double> strength_confining_kPa = {25, 100};  // sigma3 of each point's tests
  double target_dilation_deg = 6.0;   // the sand's (about 6 deg, issue 11)
  double strength_tolerance_deg = 1.0;  // peak angles within this of phi_deg count as equal
};

struct FaultConfig {               // [fault]  (MODEL.md sections 2, 3, 8)
  double dip_deg = 60.0;
  std::string sense = "reverse";   // or "normal"
  double throw_m = 0.050;          // vertical throw to reach
  double speed_m_s = 0.0;          // block speed along the fault; 0 = automatic (quasi-static)
  std::vector<double> g_levels = {1, 40, 80};
  double profile_every_m = 0.0025; // surface profile every 2.5 mm of throw
  std::vector<double> snapshot_throws_m = {0.010, 0.020, 0.030, 0.040, 0.050};
  double scan_spacing_m = 0.002;   // surface scan sampling interval
  double scan_x_min_m = -0.150;
  double scan_x_max_m = 0.850;
  double max_inertial_number = 1e-3;  // the automatic speed keeps I below this
  // Local damping while the block moves; -1 = the bed's (contact.local_damping).  Issue 15's
  // factor 6: a fault-stage setting, so that beds are shared.
  double local_damping = -1.0;
  // 0: the Eq. 13 stiffness as calibrated.  A g-level g_ref (>= 1): every contact stiffness of
  // the fault run scaled so that kappa = Kn / (p t) at mid-depth is the value Eq. 13 gives at
  // g_ref (issue 15's factor 1: kappa held at the 1 g value, with kappa_as_at_g = 1); the bed
  // is settled at the scaled stiffness before the block moves.
  double kappa_as_at_g = 0.0;
  // Disk-wall friction of every wall (base, end walls, the block's fault face) while the block
  // moves; -1 = the bed's (contact.wall_friction).  Issue 15's factor 2: a frictional
  // container on the baseline's beds.
  double wall_friction = -1.0;
};

struct BiaxialConfig {             // [biaxial]  (scarp biaxial: the material's strength)
  double width_disks = 40.0;       // specimen width in mean disk diameters
  double aspect_ratio = 2.0;       // height / width
  std::vector<double> confining_kPa = {2, 25, 50, 100};  // sigma3 of each test
  double axial_strain_end = 0.15;  // compress to this axial strain
  double max_inertial_number = 5e-5;  // the strain rate keeps I = 2 eps_dot d sqrt(rho / sigma3) at this
  double servo_tolerance = 0.01;   // the servoed walls hold sigma3 within this fraction
  double record_every = 0.001;     // a curve point every this much axial strain
};

struct OutputConfig {              // [output]
  std::string dir = "results";
  bool vtk = true;
  bool figures = true;
  double checkpoint_every_s = 60.0;  // wall-clock seconds between checkpoints
  std::string measured_profiles_csv; // optional: measured surface profiles to overlay
};

struct ExperimentConfig {
  std::string name = "study";
  std::string source_path;         // the TOML file it came from
  int threads = 0;                 // 0 = all cores
  SpecimenConfig specimen;
  ContactConfig contact;
  ConsolidationConfig consolidation;
  CalibrationConfig calibration;
  FaultConfig fault;
  BiaxialConfig biaxial;
  OutputConfig output;
};

}  // namespace scarp
