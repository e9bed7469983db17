// VTK XML output for ParaView: particles and walls as PolyData (.vtp), runs as a .pvd
// collection (a time series that ParaView opens as an animation).
//
//   VtkPolyData p = particles_to_vtk(world);            // points + standard arrays
//   p.add_point_data("marker_layer", layer_ids);        // extra arrays as needed
//   write_vtp("out/vtk/balls_0012.vtp", p);
//   write_vtp("out/vtk/walls_0012.vtp", walls_to_vtk(world.walls()));
//   write_pvd("out/vtk/balls.pvd", {{0.0, "balls_0000.vtp"}, {0.5, "balls_0012.vtp"}});
//
// Points are (x, y, 0) in metres.  Every array is either Float64 or Int32/Int64; a vector
// array has 3 components (ParaView's Glyph filter wants 3-vectors; write (vx, vy, 0)).
// Encodings: ascii (readable, round-trip precision) or base64 inline binary (the VTK "binary"
// format: uncompressed, little endian, a UInt64 byte count then the data, encoded together).
// Use Base64 (the default) for data that may hold NaN or inf: ascii writes them as "nan" and
// "inf", which VTK's ascii parser does not read.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/world.h"

namespace scarp {

struct VtkArray {
  enum class Type { Float64, Int32, Int64 };
  std::string name{};  // e.g. "radius_m", "velocity_m_s"
  Type type = Type::Float64;
  int components = 1;
  std::vector<double> f64{};        // Float64 values, tuple-major (x0 y0 z0 x1 ...)
  std::vector<std::int64_t> i64{};  // Int32 / Int64 values
  std::size_t tuples() const;
};

struct VtkPolyData {
  std::vector<double> x{}, y{};                      // point coordinates, m (z = 0)
  std::vector<std::array<std::int64_t, 2>> lines{};  // line cells: pairs of point indices
  std::vector<VtkArray> point_data{};                // one tuple per point
  // Every point that no line uses becomes a vertex cell (so ParaView shows the particles in
  // any representation); false: no vertex cells.
  bool vertices = true;
  // One tuple per cell, in VTK's cell order: the vertex cells first, then the lines.
  std::vector<VtkArray> cell_data{};

  // Adds a point-data array; throws std::invalid_argument if the size is not
  // points * components or the name is empty or already used.
  VtkPolyData& add_point_data(std::string name, std::span<const double> values, int components = 1);
  VtkPolyData& add_point_data(std::string name, std::span<const int> values, int components = 1);
  VtkPolyData& add_point_data(std::string name, std::span<const long> values, int components = 1);
  // A 3-vector array from two components (z = 0), e.g. velocity from vx, vy.
  VtkPolyData& add_point_vector(std::string name, std::span<const double> vx,
                                std::span<const double> vy);
  VtkPolyData& add_cell_data(std::string name, std::span<const double> values, int components = 1);
  VtkPolyData& add_cell_data(std::string name, std::span<const int> values, int components = 1);
  // Adds a line cell between two new points; returns the cell index.
  std::size_t add_segment(double ax, double ay, double bx, double by);
};

enum class VtkEncoding { Ascii, Base64 };

// The .vtp document.  Throws std::invalid_argument for inconsistent sizes (x vs y, arrays vs
// points, line indices out of range).
std::string vtp_string(const VtkPolyData& data, VtkEncoding encoding = VtkEncoding::Base64);
void write_vtp(const std::string& path, const VtkPolyData& data,
               VtkEncoding encoding = VtkEncoding::Base64);  // atomic

// One step of a time series: the time value (any unit: s, throw in mm...) and the data file,
// normally relative to the .pvd's folder.  part distinguishes data sets shown together at the
// same time (e.g. 0 = balls, 1 = walls).
struct PvdEntry {
  double time = 0;
  std::string file{};
  int part = 0;
};
std::string pvd_string(const std::vector<PvdEntry>& entries);
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);  // atomic

// The balls of a world: point arrays id, radius_m, tag, velocity_m_s (3), spin_rad_s,
// theta_rad, force_N (3, unbalanced force of the last step), mass_kg, kn_N_m, ks_N_m.
VtkPolyData particles_to_vtk(const World& world);
// Walls as line cells (two points each, no vertex cells), cell arrays label, group, kn_N_m,
// mu.  Write them to a second file and list both in one .pvd (part 0 balls, part 1 walls).
VtkPolyData walls_to_vtk(const std::vector<Wall>& walls);

}  // namespace scarp
