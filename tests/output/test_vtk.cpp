// VTK XML PolyData and .pvd collections: written, parsed back, values round-trip.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/world.h"
#include "io/atomic_file.h"
#include "output/base64.h"
#include "output/vtk.h"

using namespace scarp;

namespace {

// The text between the opening tag of the DataArray named `name` and its closing tag.
std::string array_body(const std::string& doc, const std::string& name,
                       std::string* tag = nullptr) {
  const std::size_t at = doc.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return "<missing>";
  const std::size_t open = doc.rfind("<DataArray", at);
  const std::size_t gt = doc.find('>', at);
  const std::size_t end = doc.find("</DataArray>", gt);
  if (tag) *tag = doc.substr(open, gt - open + 1);
  return doc.substr(gt + 1, end - gt - 1);
}

std::vector<double> parse_ascii(const std::string& body) {
  std::vector<double> v;
  const char* p = body.data();
  const char* e = p + body.size();
  while (p < e) {
    while (p < e && (*p == ' ' || *p == '\n')) ++p;
    if (p >= e) break;
    double d;
    const auto r = std::from_chars(p, e, d);
    if (r.ec != std::errc()) break;
    v.push_back(d);
    p = r.ptr;
  }
  return v;
}

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \n"), b = s.find_last_not_of(" \n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::uint64_t le64(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k)
    v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
  return v;
}

VtkPolyData sample() {
  VtkPolyData p;
  p.x = {0.001, -0.25, 1.0 / 3.0};
  p.y = {0.0, 0.2, 5e-300};
  const std::vector<double> r = {1.49e-3, 1.05e-3, 0.74e-3};
  const std::vector<int> layer = {0, 7, -1};
  const std::vector<double> vx = {0.1, -0.2, 0.3}, vy = {1e-9, 0, -4};
  const std::vector<double> kn = {0.5e7, 4.2e6, 1.234567890123e7};
  p.add_point_data("radius_m", r).add_point_data("marker_layer", layer);
  p.add_point_vector("velocity", vx, vy);
  p.add_point_data("kn_N_m", kn);
  return p;
}

}  // namespace

TEST(Vtk, AsciiRoundTrip) {
  const VtkPolyData p = sample();
  const std::string doc = vtp_string(p, VtkEncoding::Ascii);
  EXPECT_EQ(doc.rfind("<?xml", 0), 0u);
  EXPECT_NE(doc.find("<VTKFile type=\"PolyData\""), std::string::npos);
  EXPECT_NE(doc.find("NumberOfPoints=\"3\""), std::string::npos);
  EXPECT_NE(doc.find("NumberOfVerts=\"3\""), std::string::npos);
  for (const char* n : {"radius_m", "marker_layer", "velocity", "kn_N_m"})
    EXPECT_NE(doc.find(std::string("Name=\"") + n + "\""), std::string::npos) << n;

  std::string tag;
  std::vector<double> r = parse_ascii(array_body(doc, "radius_m", &tag));
  EXPECT_NE(tag.find("type=\"Float64\""), std::string::npos);
  ASSERT_EQ(r.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r[i], p.point_data[0].f64[i]);

  const std::vector<double> layer = parse_ascii(array_body(doc, "marker_layer", &tag));
  EXPECT_NE(tag.find("type=\"Int32\""), std::string::npos);
  EXPECT_EQ(layer, (std::vector<double>{0, 7, -1}));

  const std::vector<double> v = parse_ascii(array_body(doc, "velocity", &tag));
  EXPECT_NE(tag.find("NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_EQ(v, (std::vector<double>{0.1, 1e-9, 0, -0.2, 0, 0, 0.3, -4, 0}));

  const std::vector<double> kn = parse_ascii(array_body(doc, "kn_N_m"));
  EXPECT_EQ(kn[2], 1.234567890123e7);

  const std::vector<double> pts = parse_ascii(array_body(doc, "Points"));
  ASSERT_EQ(pts.size(), 9u);
  EXPECT_EQ(pts[6], 1.0 / 3.0);
  EXPECT_EQ(pts[7], 5e-300);
  EXPECT_EQ(pts[8], 0.0);
}

TEST(Vtk, Base64RoundTrip) {
  const VtkPolyData p = sample();
  const std::string doc = vtp_string(p, VtkEncoding::Base64);
  EXPECT_NE(doc.find("header_type=\"UInt64\""), std::string::npos);
  std::string tag;
  const std::string bytes = base64_decode(trimmed(array_body(doc, "radius_m", &tag)));
  EXPECT_NE(tag.find("format=\"binary\""), std::string::npos);
  ASSERT_EQ(bytes.size(), 8u + 24u);
  EXPECT_EQ(le64(bytes, 0), 24u);  // byte count header
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(std::bit_cast<double>(le64(bytes, 8 + 8 * i)), p.point_data[0].f64[i]);

  const std::string ib = base64_decode(trimmed(array_body(doc, "marker_layer")));
  ASSERT_EQ(ib.size(), 8u + 12u);
  EXPECT_EQ(le64(ib, 0), 12u);
  std::int32_t last;
  std::memcpy(&last, ib.data() + 16, 4);  // little-endian host
  EXPECT_EQ(last, -1);
}

TEST(Vtk, WallsAsLinesAndPvd) {
  std::vector<Wall> walls(2);
  walls[0] = {.ax = -0.15, .ay = 0, .bx = 0, .by = 0, .group = 0, .label = 1};
  walls[1] = {.ax = 0, .ay = 0, .bx = 0.85, .by = 0, .group = -1, .label = 2};
  const VtkPolyData w = walls_to_vtk(walls);
  const std::string doc = vtp_string(w, VtkEncoding::Ascii);
  EXPECT_NE(doc.find("NumberOfPoints=\"4\""), std::string::npos);
  EXPECT_NE(doc.find("NumberOfLines=\"2\""), std::string::npos);
  EXPECT_NE(doc.find("NumberOfVerts=\"0\""), std::string::npos);
  EXPECT_NE(doc.find("<CellData>"), std::string::npos);
  EXPECT_EQ(parse_ascii(array_body(doc, "label")), (std::vector<double>{1, 2}));
  EXPECT_EQ(parse_ascii(array_body(doc, "group")), (std::vector<double>{0, -1}));
  const std::size_t lines = doc.find("<Lines>");
  ASSERT_NE(lines, std::string::npos);
  const std::string conn = doc.substr(lines, doc.find("</Lines>") - lines);
  EXPECT_NE(conn.find("0 1 2 3"), std::string::npos);

  const std::string pvd = pvd_string(
      {{0.0, "balls_0000.vtp", 0}, {2.5, "balls_0001.vtp", 0}, {2.5, "walls_0001.vtp", 1}});
  EXPECT_NE(pvd.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(pvd.find("<DataSet timestep=\"2.5\" group=\"\" part=\"1\" file=\"walls_0001.vtp\"/>"),
            std::string::npos);
  EXPECT_NE(pvd.find("file=\"balls_0000.vtp\""), std::string::npos);

  const auto dir =
      std::filesystem::temp_directory_path() / ("scarp_vtk_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_vtp((dir / "w.vtp").string(), w);
  write_pvd((dir / "run.pvd").string(), {{0.0, "w.vtp"}});
  EXPECT_NE(read_file((dir / "w.vtp").string()).find("NumberOfLines=\"2\""), std::string::npos);
  EXPECT_NE(read_file((dir / "run.pvd").string()).find("w.vtp"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Vtk, RejectsInconsistentSizes) {
  VtkPolyData p;
  p.x = {0, 1};
  p.y = {0, 1};
  EXPECT_THROW(p.add_point_data("r", std::vector<double>{1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(p.add_point_data("", std::vector<double>{1, 2}), std::invalid_argument);
  p.add_point_data("r", std::vector<double>{1, 2});
  EXPECT_THROW(p.add_point_data("r", std::vector<double>{1, 2}), std::invalid_argument);
  p.y.push_back(3);
  EXPECT_THROW(vtp_string(p), std::invalid_argument);
  p.y.pop_back();
  p.lines.push_back({0, 5});
  EXPECT_THROW(vtp_string(p), std::invalid_argument);
}

TEST(Vtk, ParticlesFromAWorld) {
  World w;
  BallMaterial m;
  w.add_ball(0.01, 0.02, 1.49e-3, m, 3);
  w.add_ball(0.02, 0.02, 0.74e-3, m, 5);
  const VtkPolyData p = particles_to_vtk(w);
  const std::string doc = vtp_string(p, VtkEncoding::Ascii);
  EXPECT_NE(doc.find("NumberOfPoints=\"2\""), std::string::npos);
  EXPECT_EQ(parse_ascii(array_body(doc, "radius_m")), (std::vector<double>{1.49e-3, 0.74e-3}));
  EXPECT_EQ(parse_ascii(array_body(doc, "tag")), (std::vector<double>{3, 5}));
  EXPECT_EQ(parse_ascii(array_body(doc, "velocity_m_s")).size(), 6u);
  EXPECT_NE(doc.find("Name=\"kn_N_m\""), std::string::npos);
}

TEST(Base64, KnownVectorsAndRoundTrip) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  std::string all;
  for (int i = 0; i < 256; ++i) all += static_cast<char>(i);
  EXPECT_EQ(base64_decode(base64_encode(all)), all);
  EXPECT_EQ(base64_decode("Zm9v\nYmE="), "fooba");
  EXPECT_THROW(base64_decode("Zm9"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Zm!v"), std::invalid_argument);
}
