// The gripper picture (io/gripper_picture.h): the fence geometry against the hand formula
// P + s p(P) n(P), the paper's Fig. 16 case, files that exist and parse as what their extension
// says, and loud failures.
#include "holdfast/io/gripper_picture.h"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "canonical_problems.h"
#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/cup.h"

namespace holdfast {
namespace {

namespace fs = std::filesystem;
using testing::PaperExample;

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Width and height from the IHDR chunk, after the eight signature bytes every PNG starts with
// (PNG spec, sections 5.2 and 11.2.2); {-1, -1} when the signature is wrong.
std::pair<long, long> PngSize(const fs::path& file) {
  const std::string s = ReadAll(file);
  if (s.size() < 24 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || s.compare(12, 4, "IHDR") != 0)
    return {-1, -1};
  auto be32 = [&](std::size_t at) {
    long v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

// XML-ish: one <svg> root and every element closed in order (a tag stack; declarations,
// comments and self-closing tags skipped). Returns the error, empty when well nested.
std::string SvgNestingError(const std::string& s) {
  if (s.find("<svg") == std::string::npos) return "no <svg";
  std::vector<std::string> stack;
  int roots = 0;
  for (std::size_t i = s.find('<'); i != std::string::npos; i = s.find('<', i + 1)) {
    const std::size_t end = s.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = s.substr(i + 1, end - i - 1);
    if (tag.empty() || tag[0] == '?' || tag[0] == '!' || tag.back() == '/') continue;
    const bool closing = tag[0] == '/';
    const std::string name =
        tag.substr(closing ? 1 : 0, tag.find_first_of(" \t\n/", 1) - (closing ? 1 : 0));
    if (closing) {
      if (stack.empty() || stack.back() != name) return "unbalanced </" + name + ">";
      stack.pop_back();
    } else {
      if (stack.empty()) ++roots;
      stack.push_back(name);
    }
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return roots == 1 ? "" : std::to_string(roots) + " root elements";
}

// The pixels of a PNG as 0xRRGGBB, row by row, read back with cairo's own PNG reader; empty
// when the file does not load.
struct Pixels {
  int width = 0, height = 0;
  std::vector<std::uint32_t> rgb;
  [[nodiscard]] std::uint32_t At(int x, int y) const {
    return rgb.at(static_cast<std::size_t>(y) * width + x);
  }
};
Pixels ReadPng(const fs::path& file) {
  Pixels out;
  cairo_surface_t* img = cairo_image_surface_create_from_png(file.c_str());
  if (cairo_surface_status(img) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(img);
    out.width = cairo_image_surface_get_width(img);
    out.height = cairo_image_surface_get_height(img);
    const int stride = cairo_image_surface_get_stride(img);
    const unsigned char* data = cairo_image_surface_get_data(img);
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) {
        std::uint32_t v;
        std::memcpy(&v, data + static_cast<std::size_t>(y) * stride + 4 * x, 4);
        out.rgb.push_back(v & 0xffffffu);
      }
  }
  cairo_surface_destroy(img);
  return out;
}

class GripperPictureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("holdfast_picture_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    // HOLDFAST_KEEP_PICTURES=1 keeps the files to look at them.
    if (std::getenv("HOLDFAST_KEEP_PICTURES")) return;
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  // Writes both formats and checks them; returns the SVG text.
  void WriteBoth(const std::string& stem, const Gripper& gripper, const CaseResult& result,
                 double vl, const std::optional<Eigen::Vector3d>& com,
                 const GripperPictureOptions& options = {}) {
    const fs::path svg = dir_ / (stem + ".svg"), png = dir_ / (stem + ".png");
    WriteGripperPicture(svg, gripper, result, vl, com, options);
    WriteGripperPicture(png, gripper, result, vl, com, options);
    ASSERT_TRUE(fs::exists(svg));
    ASSERT_TRUE(fs::exists(png));
    EXPECT_EQ(SvgNestingError(ReadAll(svg)), "") << svg;
    EXPECT_EQ(PngSize(png), std::make_pair(long{options.width_px}, long{options.height_px}));
  }
  fs::path dir_;
};

// The paper's example at beta = 90 degrees (Table 1, Fig. 16).
struct PaperCase {
  Gripper gripper = PaperExample::MakeGripper();
  CaseResult result = EvaluateCase(gripper, PaperExample::Tilt(90), HoldCriteria{});
};

/// Four cups of four shapes and stiffnesses under a tilted, offset part: every piece kind and
/// both convex and concave corners.
Gripper MixedGripper() {
  std::vector<Cup> cups;
  cups.emplace_back(Lip::Circle(0.04, {-0.15, 0.10}), 1.0, "round");
  cups.emplace_back(Lip::Square(0.08, {0.15, 0.11}, 0.3), 1.5, "square");
  cups.emplace_back(Lip::RoundedRectangle({0.12, 0.06}, 0.02, {-0.14, -0.10}, -0.2), 0.8, "slot");
  cups.emplace_back(
      Lip::Polygon({{-0.05, -0.04}, {0.05, -0.04}, {0.05, 0.04}, {0.0, 0.0}, {-0.05, 0.04}},
                   {0.15, -0.10}, 0.0),
      1.0, "notch");
  return Gripper(std::move(cups), 101325.0);
}

LoadCase MixedLoad(double mass) {
  LoadCase load;
  load.name = "tilt 60 about (1, 0.4, 0)";
  const Eigen::Vector3d com(0.05, -0.03, -0.20);
  load.wrench = GravityWrench(
      mass, com,
      AxisAngleRotation(Eigen::Vector3d(1, 0.4, 0).normalized(), 60.0 * std::numbers::pi / 180.0),
      Eigen::Vector3d(0, 0, -9.81));
  return load;
}

TEST(FencePolyline, PaperCaseIsLongerOnTheHighPressureSide) {
  // docs/model.md "Reproducing the paper": at vl = 0.64, beta = 90, p = 5767 N/m along y = -0.1 and
  // 473 N/m along y = +0.1 (a = 0); 1 N/m is the rounding of those figures.
  const PaperCase c;
  const double scale = 1e-5;  // m per N/m
  const auto fence = FencePolyline(c.gripper.cups()[0].lip, c.result.field, 1.0, scale);
  int bottom = 0, top = 0;
  for (const auto& f : fence) {
    if (std::abs(f.base.y() + 0.1) < 1e-15 && f.normal.isApprox(Eigen::Vector2d(0, -1))) {
      ++bottom;
      EXPECT_NEAR(f.p, 5767.0, 1.0);
      // The hand formula: straight out of the edge by s p.
      EXPECT_NEAR(f.tip.y(), -0.1 - scale * f.p, 1e-15);
      EXPECT_NEAR(f.tip.x(), f.base.x(), 1e-15);
    }
    if (std::abs(f.base.y() - 0.1) < 1e-15 && f.normal.isApprox(Eigen::Vector2d(0, 1))) {
      ++top;
      EXPECT_NEAR(f.p, 473.0, 1.0);
      EXPECT_NEAR(f.tip.y(), 0.1 + scale * f.p, 1e-15);
    }
  }
  EXPECT_EQ(bottom, 48);  // default samples per piece, ends included
  EXPECT_EQ(top, 48);
  // Longer on y = -0.1 by the ratio of the pressures.
  const double long_side = scale * 5767.0, short_side = scale * 473.0;
  EXPECT_GT(long_side, 10 * short_side);
}

TEST(FencePolyline, EveryPointIsTheHandFormula) {
  // tip = P + s k (p0 + a x + b y) n(P), |n| = 1, n outward: for a CCW lip the tangent turned by
  // -90 degrees; for a circle (P - c) / r. Checked on every shape of the mixed gripper.
  const Gripper g = MixedGripper();
  const PressureField field{1200.0, 3000.0, -7000.0};
  const double scale = 2e-6;
  for (const Cup& cup : g.cups()) {
    const auto fence = FencePolyline(cup.lip, field, cup.stiffness, scale, 10);
    ASSERT_GE(fence.size(), 9u);  // a circle: one arc, its end is its start
    for (const auto& f : fence) {
      const double p = cup.stiffness * (field.p0 + field.a * f.base.x() + field.b * f.base.y());
      EXPECT_NEAR(f.p, p, 1e-9 * std::abs(p) + 1e-9);
      EXPECT_NEAR(f.normal.norm(), 1.0, 1e-14);
      EXPECT_LT((f.tip - (f.base + scale * p * f.normal)).norm(), 1e-15);
    }
  }
  // A circle: the normal is radial, outward.
  const Lip circle = Lip::Circle(0.05, {0.3, -0.2});
  for (const auto& f : FencePolyline(circle, field, 1.0, scale, 32)) {
    EXPECT_NEAR((f.base - circle.center()).norm(), 0.05, 1e-15);
    EXPECT_LT((f.normal - (f.base - circle.center()) / 0.05).norm(), 1e-12);
  }
  // A square's corner: the normal turns through the quarter between the two edges' normals,
  // at the corner point, so the fence there is a quarter circle of radius s p.
  const Lip square = Lip::Square(0.2, {0, 0}, 0);
  int at_corner = 0;
  for (const auto& f : FencePolyline(square, field, 1.0, scale, 2)) {
    if ((f.base - Eigen::Vector2d(0.1, -0.1)).norm() > 1e-15) continue;
    ++at_corner;
    EXPECT_GE(f.normal.x(), -1e-15);
    EXPECT_LE(f.normal.y(), 1e-15);
  }
  EXPECT_EQ(at_corner, 9);  // the two edges' ends and 7 turning steps
}

TEST(FencePolyline, NegativePressureGoesInward) {
  // p = 100 - 5000 y... at y = -0.1 it is 600, at y = +0.1 it is -400: the tip moves into the
  // lip there, by s |p|.
  const Lip square = Lip::Square(0.2, {0, 0}, 0);
  const PressureField field{100.0, 0.0, -5000.0};
  const double scale = 1e-5;
  int negative = 0;
  for (const auto& f : FencePolyline(square, field, 1.0, scale)) {
    if (f.p >= 0) continue;
    ++negative;
    EXPECT_LT((f.tip - f.base).dot(f.normal), 0.0);
    // Inside the square (the inward offset is at most s |p| = 4 mm, far less than L/2).
    EXPECT_LT(f.tip.cwiseAbs().maxCoeff(), 0.1 + 1e-15);
    if (f.normal.isApprox(Eigen::Vector2d(0, 1))) {
      EXPECT_NEAR(f.tip.y(), 0.1 - scale * 400.0, 1e-15);
    }
  }
  EXPECT_GT(negative, 48);
}

TEST(FrictionDirection, BalancesTheTangentialLoad) {
  // The arrows drawn are f p t(P): integrated over the lips they must balance the tangential
  // load, Fx + f \int p t_x dl = 0 and Fy + f \int p t_y dl = 0 (docs/model.md "Slip"). Checked for
  // the paper's case (K inside the lip) and the mixed gripper, by Gauss sampling of the lips
  // (the pressure is smooth, t has a kink only at K: 1e-4 of |Ft| covers the quadrature).
  const PaperCase paper;
  const Gripper mixed = MixedGripper();
  const CaseResult mixed_result = EvaluateCase(mixed, MixedLoad(8.0), HoldCriteria{});
  for (const auto* pair : {&paper.gripper, &mixed}) {
    const Gripper& g = *pair;
    const CaseResult& r = pair == &mixed ? mixed_result : paper.result;
    ASSERT_EQ(r.friction.status, FrictionStatus::kSolved);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const Cup& cup : g.cups())
      for (const auto& q : SampleLip(cup.lip, 64, 8))
        sum += r.friction.f_min * r.field.At(q.point, cup.stiffness) * q.weight *
               FrictionDirection(r.friction, q.point);
    const Eigen::Vector2d ft(r.wrench.force.x(), r.wrench.force.y());
    EXPECT_LT((sum + ft).norm(), 1e-4 * ft.norm()) << sum.transpose() << " vs " << ft.transpose();
  }
  EXPECT_TRUE(FrictionDirection(FrictionSolution{}, {0, 0}).isZero());
}

TEST(FencePolyline, TooFewSamplesThrow) {
  EXPECT_THROW(FencePolyline(Lip::Circle(0.1, {0, 0}), {}, 1.0, 1.0, 1), std::invalid_argument);
}

TEST_F(GripperPictureTest, PaperExampleFig16) {
  const PaperCase c;
  ASSERT_TRUE(c.result.friction.has_k());
  WriteBoth("paper_fig16", c.gripper, c.result, PaperExample::kVl, PaperExample::Part().com);
  // Written through a temporary and renamed: nothing else is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
  // The title carries the numbers (cairo writes text as glyphs in the SVG, so the check is on
  // the PNG's existence above and on the fence tests; here only that the SVG has content).
  EXPECT_GT(ReadAll(dir_ / "paper_fig16.svg").size(), 10000u);
}

TEST_F(GripperPictureTest, MixedFourCupGripper) {
  const Gripper g = MixedGripper();
  const CaseResult r = EvaluateCase(g, MixedLoad(8.0), HoldCriteria{});
  WriteBoth("mixed", g, r, 0.64, Eigen::Vector3d(0.05, -0.03, -0.20));
  // Without G, at another size and a larger fence.
  GripperPictureOptions small;
  small.width_px = 500;
  small.height_px = 400;
  small.fence_fraction = 0.3;
  WriteBoth("mixed_small", g, r, 0.64, std::nullopt, small);
}

TEST_F(GripperPictureTest, DetachingCaseDrawsNegativePressure) {
  // The paper's case at vl = 0.3, below vl_min: the lip at y = +0.1 is pulled off (p < 0), the
  // friction problem is undefined.
  const PaperCase c;
  HoldCriteria low;
  low.vacuum_level = 0.3;
  const CaseResult r = EvaluateCase(c.gripper, PaperExample::Tilt(90), low);
  ASSERT_LT(r.p_min.value, 0.0);
  ASSERT_FALSE(r.friction.ok());
  WriteBoth("detaching", c.gripper, r, low.vacuum_level, PaperExample::Part().com);
}

TEST_F(GripperPictureTest, NoLoadAndFarPoints) {
  // No tangential load (f = 0, no K) and a centre of mass far off the face.
  const PaperCase c;
  const CaseResult r = EvaluateCase(c.gripper, PaperExample::Tilt(0), HoldCriteria{});
  WriteBoth("upright", c.gripper, r, 0.64, Eigen::Vector3d(2.0, -1.5, -0.4));
  // A tiny picture still renders.
  GripperPictureOptions tiny;
  tiny.width_px = 1;
  tiny.height_px = 1;
  WriteBoth("tiny", c.gripper, r, 0.64, std::nullopt, tiny);
}

TEST_F(GripperPictureTest, AllowedRegionIsDrawnWithItsHolesLeftOut) {
  // A 500 x 300 mm plate with a round hole of radius 40 mm at (120, 0) mm; the region of a
  // round cup (lip radius 20 mm, rim 3 mm, margin 5 mm) is the plate inset by 28 mm, less the
  // hole grown by 28 mm: [-222, 222] x [-122, 122] mm with a hole of radius 68 mm.
  Face face;
  face.outer = {{-0.25, -0.15}, {0.25, -0.15}, {0.25, 0.15}, {-0.25, 0.15}};
  Ring hole;
  for (int k = 32; k > 0; --k) {
    const double t = 2 * std::numbers::pi * k / 32;
    hole.push_back(Eigen::Vector2d(0.12, 0.0) + 0.04 * Eigen::Vector2d(std::cos(t), std::sin(t)));
  }
  face.holes.push_back(hole);
  Cup cup(Lip::Circle(0.02, {0, 0}));
  cup.rim = 0.003;
  const PlacementRegion region = ComputePlacementRegion(face, cup, 0.0, 0.005);
  ASSERT_EQ(region.components.size(), 1u) << region.message;
  ASSERT_EQ(region.components[0].holes.size(), 1u);
  std::vector<Cup> cups;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-0.15, -0.07), Eigen::Vector2d(-0.15, 0.07),
                                   Eigen::Vector2d(0.0, -0.08), Eigen::Vector2d(0.0, 0.08)})
    cups.push_back(PlaceCup(cup, c, 0.0));
  const Gripper g(std::move(cups), 101325.0);
  // Tangential load along +y, away from the probe points below.
  LoadCase lift;
  lift.name = "lift";
  lift.wrench = Wrench::FromArray({0, 5, -50, 1.0, 0.5, 0.2});
  const CaseResult r = EvaluateCase(g, lift, HoldCriteria{});

  GripperPictureOptions with_face;
  with_face.face = &face;
  GripperPictureOptions with_region = with_face;
  with_region.region = &region;
  WriteBoth("face", g, r, 0.64, std::nullopt, with_face);
  WriteBoth("region", g, r, 0.64, std::nullopt, with_region);
  const Pixels a = ReadPng(dir_ / "face.png"), b = ReadPng(dir_ / "region.png");
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  ASSERT_FALSE(a.rgb.empty());

  // The pixels that change in the plot (left of the legend panel, which starts at x = 730 px
  // in the 1000 px design layout) span the region's bounding box.
  int x_lo = a.width, x_hi = -1, y_lo = a.height, y_hi = -1;
  long changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < 720; ++x)
      if (a.At(x, y) != b.At(x, y)) {
        ++changed;
        x_lo = std::min(x_lo, x);
        x_hi = std::max(x_hi, x);
        y_lo = std::min(y_lo, y);
        y_hi = std::max(y_hi, y);
      }
  const Eigen::AlignedBox2d box = BoundingBox(region.components[0].outer);
  ASSERT_GT(x_hi, x_lo);
  ASSERT_GT(y_hi, y_lo);
  // Equal axes: the changed box has the region's aspect ratio (0.444 / 0.244), to a pixel or two.
  EXPECT_NEAR(static_cast<double>(x_hi - x_lo) / (y_hi - y_lo), box.sizes().x() / box.sizes().y(),
              0.02);
  // The fill covers most of the box (less the hole and what the lips and fences cover).
  EXPECT_GT(changed, 0.5 * (x_hi - x_lo) * (y_hi - y_lo));

  // Model point -> pixel by the changed box.
  auto px = [&](const Eigen::Vector2d& p) {
    const double u = (p.x() - box.min().x()) / box.sizes().x();
    const double v = (p.y() - box.min().y()) / box.sizes().y();
    return std::make_pair(static_cast<int>(std::lround(x_lo + u * (x_hi - x_lo))),
                          static_cast<int>(std::lround(y_hi - v * (y_hi - y_lo))));
  };
  // Inside the region, away from lips, load, labels and the dashed axes through O: tinted
  // green over the face's grey.
  const auto [ix, iy] = px({-0.08, 0.02});
  const std::uint32_t tinted = b.At(ix, iy);
  EXPECT_NE(a.At(ix, iy), tinted);
  EXPECT_GT((tinted >> 8) & 0xff, ((tinted >> 16) & 0xff) + 20) << std::hex << tinted;
  // In the region's hole (also the face's hole, drawn white): untouched.
  const auto [hx, hy] = px({0.12, 0.02});
  EXPECT_EQ(a.At(hx, hy), b.At(hx, hy));
  EXPECT_EQ(b.At(hx, hy), 0xffffffu) << std::hex << b.At(hx, hy);
  // In the face's material between the region's hole and the face's hole (r = 58 mm): the
  // face's colour, not tinted.
  const auto [mx, my] = px({0.12, 0.058});
  EXPECT_EQ(a.At(mx, my), b.At(mx, my));
}

TEST_F(GripperPictureTest, UnwritablePathThrowsRuntimeErrorNamingTheFile) {
  const PaperCase c;
  // A path below a regular file cannot be created by anyone, root included.
  std::ofstream(dir_ / "plain_file") << "x";
  for (const char* ext : {".svg", ".png"}) {
    const fs::path bad = dir_ / "plain_file" / (std::string("picture") + ext);
    try {
      WriteGripperPicture(bad, c.gripper, c.result, 0.64, std::nullopt);
      ADD_FAILURE() << "no exception for " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
}

TEST_F(GripperPictureTest, MisuseThrowsInvalidArgument) {
  const PaperCase c;
  EXPECT_THROW(WriteGripperPicture(dir_ / "p.jpg", c.gripper, c.result, 0.64, std::nullopt),
               std::invalid_argument);
  GripperPictureOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.width_px = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("width_px"), std::string::npos) << why;
  EXPECT_THROW(WriteGripperPicture(dir_ / "p.png", c.gripper, c.result, 0.64, std::nullopt, o),
               std::invalid_argument);
  o = {};
  o.fence_fraction = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("fence_fraction"), std::string::npos) << why;
  o = {};
  o.samples_per_piece = 1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("samples_per_piece"), std::string::npos) << why;
  EXPECT_FALSE(fs::exists(dir_ / "p.jpg"));
  EXPECT_FALSE(fs::exists(dir_ / "p.png"));
}

}  // namespace
}  // namespace holdfast
