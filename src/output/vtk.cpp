#include "output/vtk.h"

#include "io/number.h"
#include "output/markup.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.h"
#include "output/base64.h"

namespace scarp {

std::size_t VtkArray::tuples() const {
  const std::size_t n = type == Type::Float64 ? f64.size() : i64.size();
  return components > 0 ? n / static_cast<std::size_t>(components) : 0;
}

namespace {

void check_new_array(const std::vector<VtkArray>& arrays, const std::string& name, std::size_t n,
                     std::size_t tuples, int components, const char* what) {
  if (name.empty())
    throw std::invalid_argument(std::string("VTK ") + what + " array without a name");
  for (const auto& a : arrays)
    if (a.name == name)
      throw std::invalid_argument(std::string("VTK ") + what + " array '" + name + "' added twice");
  if (components < 1 || n != tuples * static_cast<std::size_t>(components))
    throw std::invalid_argument(std::string("VTK ") + what + " array '" + name + "' has " +
                                std::to_string(n) + " values, expected " + std::to_string(tuples) +
                                " x " + std::to_string(components));
}

template <class T>
VtkArray int_array(std::string name, std::span<const T> values, int components,
                   VtkArray::Type type) {
  VtkArray a;
  a.name = std::move(name);
  a.type = type;
  a.components = components;
  a.i64.assign(values.begin(), values.end());
  return a;
}

VtkArray::Type int_type_for(std::span<const long> values) {
  for (long v : values)
    if (v < INT32_MIN || v > INT32_MAX) return VtkArray::Type::Int64;
  return VtkArray::Type::Int32;
}

std::size_t vertex_cell_count(const VtkPolyData& d) {
  if (!d.vertices) return 0;
  std::vector<char> used(d.x.size(), 0);
  for (const auto& l : d.lines)
    for (auto p : l)
      if (p >= 0 && static_cast<std::size_t>(p) < used.size())
        used[static_cast<std::size_t>(p)] = 1;
  std::size_t n = 0;
  for (char u : used) n += u ? 0 : 1;
  return n;
}

// VTK's ascii reader accepts nan/inf spelled as C's strtod does, as append_shortest writes them.
void append_number(std::string& out, double v) { append_shortest(out, v); }
void append_number(std::string& out, std::int64_t v) { append_shortest(out, static_cast<long long>(v)); }

template <class T>  // an unsigned integer type
void append_le(std::string& bytes, T v) {
  for (std::size_t k = 0; k < sizeof(T); ++k) bytes += static_cast<char>((v >> (8 * k)) & 0xFFu);
}

// One <DataArray> element with its data.
class ArrayWriter {
 public:
  ArrayWriter(std::string& out, VtkEncoding enc) : out_(out), enc_(enc) {}

  void f64(const std::string& name, int components, std::span<const double> v, int indent) {
    open("Float64", name, components, indent);
    if (enc_ == VtkEncoding::Ascii) {
      ascii(v, components, indent);
    } else {
      std::string bytes;
      bytes.reserve(8 + v.size() * 8);
      append_le<std::uint64_t>(bytes, v.size() * 8);
      for (double d : v) append_le(bytes, std::bit_cast<std::uint64_t>(d));
      binary(bytes, indent);
    }
    close(indent);
  }

  void ints(const std::string& name, VtkArray::Type type, int components,
            std::span<const std::int64_t> v, int indent) {
    const bool i32 = type == VtkArray::Type::Int32;
    open(i32 ? "Int32" : "Int64", name, components, indent);
    if (enc_ == VtkEncoding::Ascii) {
      ascii(v, components, indent);
    } else {
      std::string bytes;
      const std::size_t w = i32 ? 4 : 8;
      bytes.reserve(8 + v.size() * w);
      append_le<std::uint64_t>(bytes, v.size() * w);
      for (std::int64_t d : v) {
        if (i32) {
          if (d < INT32_MIN || d > INT32_MAX)
            throw std::invalid_argument("VTK Int32 array '" + name + "' holds " +
                                        std::to_string(d));
          append_le(bytes, static_cast<std::uint32_t>(static_cast<std::int32_t>(d)));
        } else {
          append_le(bytes, static_cast<std::uint64_t>(d));
        }
      }
      binary(bytes, indent);
    }
    close(indent);
  }

 private:
  void open(const char* type, const std::string& name, int components, int indent) {
    out_.append(static_cast<std::size_t>(indent), ' ');
    out_ += "<DataArray type=\"";
    out_ += type;
    out_ += '"';
    if (!name.empty()) out_ += " Name=\"" + markup_escape(name) + '"';
    if (components != 1) out_ += " NumberOfComponents=\"" + std::to_string(components) + '"';
    out_ += enc_ == VtkEncoding::Ascii ? " format=\"ascii\">\n" : " format=\"binary\">\n";
  }
  void close(int indent) {
    out_.append(static_cast<std::size_t>(indent), ' ');
    out_ += "</DataArray>\n";
  }
  template <class T>
  void ascii(std::span<const T> v, int components, int indent) {
    // A line per few tuples keeps files readable and diffable.
    const std::size_t per_line = static_cast<std::size_t>(components) *
                                 std::max<std::size_t>(1, 6 / static_cast<std::size_t>(components));
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k % per_line == 0) {
        if (k) out_ += '\n';
        out_.append(static_cast<std::size_t>(indent + 2), ' ');
      } else {
        out_ += ' ';
      }
      append_number(out_, v[k]);
    }
    if (!v.empty()) out_ += '\n';
  }
  void binary(const std::string& bytes, int indent) {
    out_.append(static_cast<std::size_t>(indent + 2), ' ');
    out_ += base64_encode(bytes);
    out_ += '\n';
  }

  std::string& out_;
  VtkEncoding enc_;
};

void write_arrays(ArrayWriter& w, const std::vector<VtkArray>& arrays, int indent) {
  for (const auto& a : arrays) {
    if (a.type == VtkArray::Type::Float64)
      w.f64(a.name, a.components, a.f64, indent);
    else
      w.ints(a.name, a.type, a.components, a.i64, indent);
  }
}

void check_arrays(const std::vector<VtkArray>& arrays, std::size_t tuples, const char* what) {
  for (const auto& a : arrays) {
    const std::size_t n = a.type == VtkArray::Type::Float64 ? a.f64.size() : a.i64.size();
    if (a.components < 1 || n != tuples * static_cast<std::size_t>(a.components))
      throw std::invalid_argument(std::string("VTK ") + what + " array '" + a.name + "' has " +
                                  std::to_string(n) + " values, expected " +
                                  std::to_string(tuples) + " x " + std::to_string(a.components));
  }
}

}  // namespace

VtkPolyData& VtkPolyData::add_point_data(std::string name, std::span<const double> values,
                                         int components) {
  check_new_array(point_data, name, values.size(), x.size(), components, "point");
  VtkArray a;
  a.name = std::move(name);
  a.components = components;
  a.f64.assign(values.begin(), values.end());
  point_data.push_back(std::move(a));
  return *this;
}

VtkPolyData& VtkPolyData::add_point_data(std::string name, std::span<const int> values,
                                         int components) {
  check_new_array(point_data, name, values.size(), x.size(), components, "point");
  point_data.push_back(int_array(std::move(name), values, components, VtkArray::Type::Int32));
  return *this;
}

VtkPolyData& VtkPolyData::add_point_data(std::string name, std::span<const long> values,
                                         int components) {
  check_new_array(point_data, name, values.size(), x.size(), components, "point");
  point_data.push_back(int_array(std::move(name), values, components, int_type_for(values)));
  return *this;
}

VtkPolyData& VtkPolyData::add_point_vector(std::string name, std::span<const double> vx,
                                           std::span<const double> vy) {
  if (vx.size() != vy.size())
    throw std::invalid_argument("VTK vector array '" + name + "': components differ in size");
  std::vector<double> v(vx.size() * 3);
  for (std::size_t i = 0; i < vx.size(); ++i) {
    v[3 * i] = vx[i];
    v[3 * i + 1] = vy[i];
    v[3 * i + 2] = 0.0;
  }
  return add_point_data(std::move(name), std::span<const double>(v), 3);
}

VtkPolyData& VtkPolyData::add_cell_data(std::string name, std::span<const double> values,
                                        int components) {
  check_new_array(cell_data, name, values.size(), vertex_cell_count(*this) + lines.size(),
                  components, "cell");
  VtkArray a;
  a.name = std::move(name);
  a.components = components;
  a.f64.assign(values.begin(), values.end());
  cell_data.push_back(std::move(a));
  return *this;
}

VtkPolyData& VtkPolyData::add_cell_data(std::string name, std::span<const int> values,
                                        int components) {
  check_new_array(cell_data, name, values.size(), vertex_cell_count(*this) + lines.size(),
                  components, "cell");
  cell_data.push_back(int_array(std::move(name), values, components, VtkArray::Type::Int32));
  return *this;
}

std::size_t VtkPolyData::add_segment(double ax, double ay, double bx, double by) {
  const auto a = static_cast<std::int64_t>(x.size());
  x.push_back(ax);
  y.push_back(ay);
  x.push_back(bx);
  y.push_back(by);
  lines.push_back({a, a + 1});
  return lines.size() - 1;
}

std::string vtp_string(const VtkPolyData& d, VtkEncoding enc) {
  const std::size_t np = d.x.size();
  if (d.y.size() != np)
    throw std::invalid_argument("VTK polydata: " + std::to_string(np) + " x but " +
                                std::to_string(d.y.size()) + " y coordinates");
  for (const auto& l : d.lines)
    for (auto p : l)
      if (p < 0 || static_cast<std::size_t>(p) >= np)
        throw std::invalid_argument("VTK polydata: line uses point " + std::to_string(p) + " of " +
                                    std::to_string(np));
  check_arrays(d.point_data, np, "point");

  // Vertex cells: every point no line uses.
  std::vector<std::int64_t> verts;
  if (d.vertices) {
    std::vector<char> used(np, 0);
    for (const auto& l : d.lines)
      for (auto p : l) used[static_cast<std::size_t>(p)] = 1;
    for (std::size_t i = 0; i < np; ++i)
      if (!used[i]) verts.push_back(static_cast<std::int64_t>(i));
  }
  check_arrays(d.cell_data, verts.size() + d.lines.size(), "cell");

  std::string out;
  out.reserve(enc == VtkEncoding::Ascii ? np * 200 : np * 120);
  out += "<?xml version=\"1.0\"?>\n";
  out +=
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n";
  out += "  <PolyData>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfVerts=\"" +
         std::to_string(verts.size()) + "\" NumberOfLines=\"" + std::to_string(d.lines.size()) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  ArrayWriter w(out, enc);

  if (!d.point_data.empty()) {
    out += "      <PointData>\n";
    write_arrays(w, d.point_data, 8);
    out += "      </PointData>\n";
  }
  if (!d.cell_data.empty()) {
    out += "      <CellData>\n";
    write_arrays(w, d.cell_data, 8);
    out += "      </CellData>\n";
  }
  out += "      <Points>\n";
  {
    std::vector<double> p(np * 3);
    for (std::size_t i = 0; i < np; ++i) {
      p[3 * i] = d.x[i];
      p[3 * i + 1] = d.y[i];
      p[3 * i + 2] = 0.0;
    }
    w.f64("Points", 3, p, 8);
  }
  out += "      </Points>\n";
  if (!verts.empty()) {
    std::vector<std::int64_t> offsets(verts.size());
    for (std::size_t i = 0; i < verts.size(); ++i) offsets[i] = static_cast<std::int64_t>(i + 1);
    out += "      <Verts>\n";
    w.ints("connectivity", VtkArray::Type::Int64, 1, verts, 8);
    w.ints("offsets", VtkArray::Type::Int64, 1, offsets, 8);
    out += "      </Verts>\n";
  }
  if (!d.lines.empty()) {
    std::vector<std::int64_t> conn, offsets;
    conn.reserve(d.lines.size() * 2);
    for (std::size_t i = 0; i < d.lines.size(); ++i) {
      conn.push_back(d.lines[i][0]);
      conn.push_back(d.lines[i][1]);
      offsets.push_back(static_cast<std::int64_t>(2 * (i + 1)));
    }
    out += "      <Lines>\n";
    w.ints("connectivity", VtkArray::Type::Int64, 1, conn, 8);
    w.ints("offsets", VtkArray::Type::Int64, 1, offsets, 8);
    out += "      </Lines>\n";
  }
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

void write_vtp(const std::string& path, const VtkPolyData& data, VtkEncoding encoding) {
  write_file_atomic(path, vtp_string(data, encoding));
}

std::string pvd_string(const std::vector<PvdEntry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& e : entries) {
    out += "    <DataSet timestep=\"";
    append_number(out, e.time);
    out += "\" group=\"\" part=\"" + std::to_string(e.part) + "\" file=\"" + markup_escape(e.file) +
           "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  write_file_atomic(path, pvd_string(entries));
}

VtkPolyData particles_to_vtk(const World& world) {
  VtkPolyData p;
  p.x = world.x();
  p.y = world.y();
  p.add_point_data("id", std::span<const long>(world.id()));
  p.add_point_data("radius_m", std::span<const double>(world.radius()));
  p.add_point_data("tag", std::span<const int>(world.tag()));
  p.add_point_vector("velocity_m_s", world.vx(), world.vy());
  p.add_point_data("spin_rad_s", std::span<const double>(world.spin()));
  p.add_point_data("theta_rad", std::span<const double>(world.theta()));
  if (world.force_x().size() == world.size() && world.force_y().size() == world.size())
    p.add_point_vector("force_N", world.force_x(), world.force_y());
  p.add_point_data("mass_kg", std::span<const double>(world.mass()));
  p.add_point_data("kn_N_m", std::span<const double>(world.kn()));
  p.add_point_data("ks_N_m", std::span<const double>(world.ks()));
  return p;
}

VtkPolyData walls_to_vtk(const std::vector<Wall>& walls) {
  VtkPolyData p;
  p.vertices = false;
  std::vector<int> label, group;
  std::vector<double> kn, mu;
  for (const auto& w : walls) {
    p.add_segment(w.ax, w.ay, w.bx, w.by);
    label.push_back(w.label);
    group.push_back(w.group);
    kn.push_back(w.kn);
    mu.push_back(w.mu);
  }
  p.add_cell_data("label", std::span<const int>(label));
  p.add_cell_data("group", std::span<const int>(group));
  p.add_cell_data("kn_N_m", std::span<const double>(kn));
  p.add_cell_data("mu", std::span<const double>(mu));
  return p;
}

}  // namespace scarp
