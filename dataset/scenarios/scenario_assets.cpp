#include "dataset/scenarios/scenario_assets.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/scenarios/panda_kinematics.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

Vector3d Rgb(int red, int green, int blue) { return Vector3d(red, green, blue) / 255.0; }

const Vector3d kMetal = Rgb(185, 188, 192);

// ---------------------------------------------------------------------------------------------
// Mesh building blocks.

Mesh Painted(Mesh mesh, const Vector3d& color) {
  mesh.colors.assign(mesh.vertices.size(), color);
  return mesh;
}

Mesh Moved(const Mesh& mesh, const Vector3d& translation,
           const Matrix3d& rotation = Matrix3d::Identity()) {
  return TransformedMesh(mesh, rotation, translation);
}

// Non-uniform scaling; normals go through the inverse transpose and are renormalised.
Mesh Scaled(Mesh mesh, const Vector3d& scale) {
  for (Vector3d& vertex : mesh.vertices) vertex = vertex.cwiseProduct(scale);
  for (Vector3d& normal : mesh.normals) normal = normal.cwiseQuotient(scale).normalized();
  return mesh;
}

// One mesh from several: vertex colours survive only when every part has them (a multi-coloured
// asset paints every part), UVs only when every part has them; textures are set after merging.
Mesh Merged(const std::vector<Mesh>& parts) {
  bool all_colors = true, any_colors = false, all_uvs = true;
  for (const Mesh& part : parts) {
    all_colors = all_colors && !part.colors.empty();
    any_colors = any_colors || !part.colors.empty();
    all_uvs = all_uvs && !part.uvs.empty();
  }
  if (any_colors && !all_colors) {
    throw std::logic_error("Merged: either every part or no part may carry vertex colours");
  }
  Mesh merged;
  for (const Mesh& part : parts) {
    const int offset = static_cast<int>(merged.vertices.size());
    merged.vertices.insert(merged.vertices.end(), part.vertices.begin(), part.vertices.end());
    merged.normals.insert(merged.normals.end(), part.normals.begin(), part.normals.end());
    if (all_colors) merged.colors.insert(merged.colors.end(), part.colors.begin(), part.colors.end());
    if (all_uvs) merged.uvs.insert(merged.uvs.end(), part.uvs.begin(), part.uvs.end());
    for (const Eigen::Vector3i& triangle : part.triangles) {
      merged.triangles.push_back(triangle + Eigen::Vector3i::Constant(offset));
    }
  }
  if (merged.normals.size() != merged.vertices.size()) {
    merged.normals.clear();
    ComputeVertexNormals(merged);
  }
  return merged;
}

Mesh BoxAt(const Vector3d& size, const Vector3d& centre, const Vector3d& color,
           const Matrix3d& rotation = Matrix3d::Identity()) {
  return Painted(Moved(MakeBox(size), centre, rotation), color);
}

Mesh CylinderAt(double radius, double height, const Vector3d& centre, const Vector3d& color,
                int slices = 24, const Matrix3d& rotation = Matrix3d::Identity()) {
  return Painted(Moved(MakeCylinder(radius, height, slices), centre, rotation), color);
}

// A cylinder whose axis runs from `from` to `to`.
Mesh CylinderBetween(const Vector3d& from, const Vector3d& to, double radius, const Vector3d& color,
                     int slices = 20) {
  const Vector3d axis = to - from;
  const Matrix3d rotation =
      Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis).toRotationMatrix();
  return CylinderAt(radius, axis.norm(), 0.5 * (from + to), color, slices, rotation);
}

Matrix3d RotationZ(double angle) { return AxisAngleRotation(Vector3d::UnitZ(), angle); }
Matrix3d RotationX(double angle) { return AxisAngleRotation(Vector3d::UnitX(), angle); }
Matrix3d RotationY(double angle) { return AxisAngleRotation(Vector3d::UnitY(), angle); }

// The arc [begin, end] (radians from +x towards +z) of a torus about the y axis, centred on the
// origin: `major` is the radius of the tube's centre line, `minor` the tube radius.
Mesh TorusArc(double major, double minor, double begin, double end, int segments,
              int tube_segments) {
  Mesh mesh;
  for (int i = 0; i <= segments; ++i) {
    const double phi = begin + (end - begin) * i / segments;
    const Vector3d radial(std::cos(phi), 0.0, std::sin(phi));
    for (int j = 0; j <= tube_segments; ++j) {
      const double theta = 2.0 * M_PI * j / tube_segments;
      const Vector3d normal = std::cos(theta) * radial + std::sin(theta) * Vector3d::UnitY();
      mesh.vertices.push_back(major * radial + minor * normal);
      mesh.normals.push_back(normal);
    }
  }
  const int row = tube_segments + 1;
  for (int i = 0; i < segments; ++i) {
    for (int j = 0; j < tube_segments; ++j) {
      const int a = i * row + j, b = a + row, c = b + 1, d = a + 1;
      // d(phi) x d(theta) points into the tube, so the winding runs the other way.
      mesh.triangles.emplace_back(a, c, b);
      mesh.triangles.emplace_back(a, d, c);
    }
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Printed labels: deterministic texture atlases drawn with OpenCV.

cv::Scalar Bgr(const Vector3d& rgb) {
  return cv::Scalar(std::round(255 * rgb.z()), std::round(255 * rgb.y()), std::round(255 * rgb.x()));
}

// How one face of a package is printed. Fractions are of the face's height (0 bottom, 1 top).
struct PanelStyle {
  Vector3d background;
  Vector3d band = Vector3d::Zero();  ///< a full-width band of [band_bottom, band_top]
  double band_bottom = 0.0, band_top = 0.0;
  Vector3d logo = Vector3d::Zero();  ///< a centred block around logo_centre
  double logo_centre = 0.7, logo_height = 0.0, logo_width = 0.7;
  bool ellipse_logo = false;
  Vector3d ink = Rgb(30, 30, 30);     ///< pseudo-text rows in [text_bottom, text_top]
  double text_bottom = 0.0, text_top = 0.0;
  int text_rows = 0;
  double rim = 0.0;  ///< metal strips of this height fraction at the top and the bottom (cans)
};

// Draws `style` into `cell` of `image` (pixel rows grow downwards, fractions upwards).
void DrawPanel(cv::Mat& image, const cv::Rect& cell, const PanelStyle& style, Rng& rng) {
  auto y_of = [&](double fraction) {
    return cell.y + static_cast<int>(std::round((1.0 - fraction) * cell.height));
  };
  cv::rectangle(image, cell, Bgr(style.background), cv::FILLED);
  if (style.rim > 0.0) {
    const int rim = static_cast<int>(std::round(style.rim * cell.height));
    cv::rectangle(image, cv::Rect(cell.x, cell.y, cell.width, rim), Bgr(kMetal), cv::FILLED);
    cv::rectangle(image, cv::Rect(cell.x, cell.y + cell.height - rim, cell.width, rim), Bgr(kMetal),
                  cv::FILLED);
  }
  if (style.band_top > style.band_bottom) {
    cv::rectangle(image, cv::Point(cell.x, y_of(style.band_top)),
                  cv::Point(cell.x + cell.width - 1, y_of(style.band_bottom)), Bgr(style.band),
                  cv::FILLED);
  }
  if (style.logo_height > 0.0) {
    const cv::Point centre(cell.x + cell.width / 2, y_of(style.logo_centre));
    const cv::Size half(static_cast<int>(0.5 * style.logo_width * cell.width),
                        static_cast<int>(0.5 * style.logo_height * cell.height));
    if (style.ellipse_logo) {
      cv::ellipse(image, centre, half, 0, 0, 360, Bgr(style.logo), cv::FILLED);
    } else {
      cv::rectangle(image, centre - cv::Point(half.width, half.height),
                    centre + cv::Point(half.width, half.height), Bgr(style.logo), cv::FILLED);
    }
  }
  if (style.text_rows > 0) {
    const double pitch = (style.text_top - style.text_bottom) / style.text_rows;
    const int margin = std::max(2, cell.width / 12);
    for (int row = 0; row < style.text_rows; ++row) {
      const int top = y_of(style.text_top - row * pitch);
      const int bottom = y_of(style.text_top - (row + 0.6) * pitch);
      int x = cell.x + margin;
      while (true) {
        const int word = static_cast<int>(rng.UniformInt(cell.width / 16 + 1, cell.width / 5 + 2));
        if (x + word > cell.x + cell.width - margin) break;
        cv::rectangle(image, cv::Point(x, top), cv::Point(x + word - 1, bottom), Bgr(style.ink),
                      cv::FILLED);
        x += word + std::max(2, cell.width / 24);
      }
    }
  }
}

// A box of `size` standing on z = 0 whose six faces are printed from one 3 x 2 atlas:
// faces in MakeBox's order +x, -x, +y, -y, +z, -z, each with its v axis upwards (+z) on the sides.
Mesh PrintedBox(const Vector3d& size, const std::array<PanelStyle, 6>& faces, uint32_t seed) {
  constexpr int kCell = 128;
  Mesh mesh = Moved(MakeBox(size), Vector3d(0, 0, 0.5 * size.z()));
  cv::Mat atlas(2 * kCell, 3 * kCell, CV_8UC3);
  Rng rng(seed);
  for (int face = 0; face < 6; ++face) {
    const int column = face % 3, row = face / 3;  // row 0 is the bottom of the image (v = 0)
    DrawPanel(atlas, cv::Rect(column * kCell, (1 - row) * kCell, kCell, kCell), faces[face], rng);
    for (int corner = 0; corner < 4; ++corner) {
      Vector2d& uv = mesh.uvs[4 * face + corner];
      // Inset by a few texels so bilinear lookups never read the neighbouring face.
      uv = Vector2d((column + 0.03 + 0.94 * uv.x()) / 3.0, (row + 0.03 + 0.94 * uv.y()) / 2.0);
    }
  }
  mesh.texture = atlas;
  return mesh;
}

// A can of `radius` and `height` standing on z = 0: the side is printed from the top half of a
// 4:1 atlas (`side` with fractions along the height), the lids are metal discs from the bottom.
Mesh PrintedCan(double radius, double height, const PanelStyle& side, uint32_t seed) {
  constexpr int kWidth = 512, kHeight = 256, kSlices = 48;
  Mesh mesh = Moved(MakeCylinder(radius, height, kSlices), Vector3d(0, 0, 0.5 * height));
  cv::Mat atlas(kHeight, kWidth, CV_8UC3, Bgr(kMetal));
  Rng rng(seed);
  DrawPanel(atlas, cv::Rect(0, 0, kWidth, kHeight / 2), side, rng);
  for (int lid = 0; lid < 2; ++lid) {
    const cv::Point centre(kHeight / 4 + lid * kHeight / 2, 3 * kHeight / 4);
    for (int ring = 0; ring < 3; ++ring) {
      cv::circle(atlas, centre, kHeight / 4 - 6 - 14 * ring, Bgr(0.8 * kMetal), 2);
    }
  }
  const int side_vertices = 2 * (kSlices + 1), lid_vertices = kSlices + 1;
  for (int i = 0; i < static_cast<int>(mesh.uvs.size()); ++i) {
    Vector2d& uv = mesh.uvs[i];
    if (i < side_vertices) {
      uv = Vector2d(uv.x(), 0.5 + 0.01 + 0.48 * uv.y());
    } else {
      const int lid = (i - side_vertices) / lid_vertices;  // 0 bottom, 1 top
      uv = Vector2d((lid + 0.05 + 0.9 * uv.x()) / 4.0, (0.05 + 0.9 * uv.y()) / 2.0);
    }
  }
  mesh.texture = atlas;
  return mesh;
}

// A flat texture of `cells` x `cells` floor slabs with joints and a seeded shade per slab,
// mapped once over a plane of `size` (MakePlane's UVs).
Mesh SlabFloor(double size, int cells, const Vector3d& base, double shade_spread,
               const Vector3d& joint, uint32_t seed) {
  constexpr int kSlab = 32;
  Mesh mesh = MakePlane(size, size, cells);
  cv::Mat image(cells * kSlab, cells * kSlab, CV_8UC3);
  Rng rng(seed);
  for (int row = 0; row < cells; ++row) {
    for (int column = 0; column < cells; ++column) {
      const Vector3d shade =
          (base * (1.0 + rng.Uniform(-shade_spread, shade_spread))).cwiseMax(0.0).cwiseMin(1.0);
      const cv::Rect slab(column * kSlab, row * kSlab, kSlab, kSlab);
      cv::rectangle(image, slab, Bgr(shade), cv::FILLED);
      // A few darker specks, as in troweled concrete.
      for (int speck = 0; speck < 6; ++speck) {
        const cv::Point at(slab.x + static_cast<int>(rng.UniformInt(3, kSlab - 4)),
                           slab.y + static_cast<int>(rng.UniformInt(3, kSlab - 4)));
        cv::circle(image, at, 1, Bgr(0.85 * shade), cv::FILLED);
      }
      cv::rectangle(image, slab, Bgr(joint), 1);
    }
  }
  mesh.texture = image;
  return mesh;
}

Material Matte(const Vector3d& albedo, double specular = 0.1) {
  Material material;
  material.albedo = albedo;
  material.specular = specular;
  material.shininess = 16.0;
  return material;
}

// ---------------------------------------------------------------------------------------------
// YCB objects (Calli et al., "The YCB object and model set", IEEE RAM 2015, Table 1).

Asset FoamBrick() {
  return {"foam_brick", Moved(MakeBox({0.050, 0.075, 0.050}), Vector3d(0, 0, 0.025)),
          Matte(Rgb(232, 84, 38), 0.02)};
}

Asset CrackerBox() {
  PanelStyle front;
  front.background = Rgb(200, 30, 35);
  front.band = Rgb(250, 200, 40), front.band_bottom = 0.18, front.band_top = 0.52;
  front.logo = Rgb(255, 225, 60), front.logo_centre = 0.74, front.logo_height = 0.22;
  front.ellipse_logo = true;
  front.ink = Rgb(110, 20, 20), front.text_bottom = 0.04, front.text_top = 0.16, front.text_rows = 2;
  PanelStyle side;
  side.background = Rgb(200, 30, 35);
  side.ink = Rgb(255, 235, 200), side.text_bottom = 0.1, side.text_top = 0.85, side.text_rows = 9;
  PanelStyle lid = side;
  lid.text_rows = 0, lid.band = Rgb(250, 200, 40), lid.band_bottom = 0.4, lid.band_top = 0.6;
  return {"cracker_box", PrintedBox({0.158, 0.060, 0.210}, {side, side, front, front, lid, lid}, 3),
          Matte(Vector3d::Constant(0.7), 0.15)};
}

Asset SugarBox() {
  PanelStyle front;
  front.background = Rgb(250, 215, 40);
  front.band = Rgb(250, 250, 245), front.band_bottom = 0.05, front.band_top = 0.38;
  front.logo = Rgb(215, 35, 30), front.logo_centre = 0.7, front.logo_height = 0.12;
  front.logo_width = 0.8;
  front.ink = Rgb(60, 50, 30), front.text_bottom = 0.08, front.text_top = 0.34, front.text_rows = 4;
  PanelStyle side;
  side.background = Rgb(250, 215, 40);
  side.ink = Rgb(60, 50, 30), side.text_bottom = 0.1, side.text_top = 0.9, side.text_rows = 10;
  PanelStyle lid;
  lid.background = Rgb(250, 250, 245);
  return {"sugar_box", PrintedBox({0.089, 0.038, 0.175}, {side, side, front, front, lid, lid}, 4),
          Matte(Vector3d::Constant(0.7), 0.15)};
}

Asset TomatoSoupCan() {
  PanelStyle label;
  label.background = Rgb(250, 248, 240);
  label.rim = 0.06;
  label.band = Rgb(205, 25, 30), label.band_bottom = 0.5, label.band_top = 0.94;
  label.logo = Rgb(250, 245, 235), label.logo_centre = 0.72, label.logo_height = 0.16;
  label.logo_width = 0.3;
  label.ink = Rgb(205, 25, 30), label.text_bottom = 0.1, label.text_top = 0.45, label.text_rows = 3;
  return {"tomato_soup_can", PrintedCan(0.033, 0.101, label, 5), Matte(Vector3d::Constant(0.7), 0.3)};
}

Asset TunaFishCan() {
  PanelStyle label;
  label.background = Rgb(40, 90, 170);
  label.rim = 0.12;
  label.logo = Rgb(250, 210, 60), label.logo_centre = 0.5, label.logo_height = 0.4;
  label.logo_width = 0.2, label.ellipse_logo = true;
  label.ink = Rgb(245, 245, 245), label.text_bottom = 0.25, label.text_top = 0.75;
  label.text_rows = 2;
  return {"tuna_fish_can", PrintedCan(0.0425, 0.033, label, 7), Matte(Vector3d::Constant(0.7), 0.4)};
}

Asset MustardBottle() {
  // Published 50 x 85 x 175 mm: an oval body 85 x 50 mm, a shoulder, the cap and the nozzle.
  const Vector3d yellow = Rgb(245, 200, 20);
  const double body_height = 0.135;
  std::vector<Mesh> parts;
  parts.push_back(Painted(Scaled(Moved(MakeCylinder(1.0, body_height, 40), {0, 0, 0.5 * body_height}),
                                 {0.0425, 0.025, 1.0}),
                          yellow));
  parts.push_back(Painted(Scaled(Moved(MakeCylinder(1.0, 0.012, 40), {0, 0, body_height + 0.006}),
                                 {0.030, 0.019, 1.0}),
                          yellow));
  parts.push_back(CylinderAt(0.015, 0.018, {0, 0, 0.147 + 0.009}, Rgb(240, 180, 10)));
  parts.push_back(CylinderAt(0.0075, 0.007, {0, 0, 0.165 + 0.0035}, Rgb(240, 180, 10), 16));
  parts.push_back(CylinderAt(0.0035, 0.003, {0, 0, 0.172 + 0.0015}, Rgb(200, 30, 30), 12));
  Material material = Matte(yellow, 0.35);
  material.shininess = 40.0;
  // A red printed label with white pseudo-text around the middle of the body.
  material.procedural.kind = ProceduralTexture::Kind::kLabel;
  material.procedural.color_a = Rgb(200, 35, 35);
  material.procedural.color_b = Rgb(250, 245, 235);
  material.procedural.label_centre_z = 0.07;
  material.procedural.label_height = 0.055;
  material.procedural.period = 0.012;
  material.procedural.pattern_seed = 6;
  return {"mustard_bottle", Merged(parts), material};
}

Asset GelatinBox() {
  PanelStyle top;
  top.background = Rgb(210, 25, 40);
  top.logo = Rgb(250, 250, 250), top.logo_centre = 0.62, top.logo_height = 0.25;
  top.logo_width = 0.75;
  top.ink = Rgb(250, 230, 230), top.text_bottom = 0.1, top.text_top = 0.4, top.text_rows = 3;
  PanelStyle side;
  side.background = Rgb(210, 25, 40);
  side.ink = Rgb(250, 230, 230), side.text_bottom = 0.2, side.text_top = 0.8, side.text_rows = 2;
  PanelStyle bottom;
  bottom.background = Rgb(235, 230, 225);
  bottom.ink = Rgb(60, 60, 60), bottom.text_bottom = 0.1, bottom.text_top = 0.9, bottom.text_rows = 6;
  // Lying flat: the big printed faces are top and bottom.
  return {"gelatin_box", PrintedBox({0.085, 0.073, 0.028}, {side, side, side, side, top, bottom}, 9),
          Matte(Vector3d::Constant(0.7), 0.15)};
}

Asset PottedMeatCan() {
  PanelStyle front;
  front.background = Rgb(25, 55, 150);
  front.band = Rgb(250, 200, 30), front.band_bottom = 0.1, front.band_top = 0.3;
  front.logo = Rgb(250, 200, 30), front.logo_centre = 0.65, front.logo_height = 0.25;
  front.logo_width = 0.6;
  front.ink = Rgb(25, 55, 150), front.text_bottom = 0.13, front.text_top = 0.27, front.text_rows = 1;
  PanelStyle side;
  side.background = Rgb(25, 55, 150);
  side.ink = Rgb(240, 240, 240), side.text_bottom = 0.2, side.text_top = 0.8, side.text_rows = 4;
  PanelStyle lid;
  lid.background = kMetal;
  lid.logo = 0.85 * kMetal, lid.logo_centre = 0.5, lid.logo_height = 0.8, lid.logo_width = 0.85;
  return {"potted_meat_can",
          PrintedBox({0.097, 0.050, 0.082}, {side, side, front, front, lid, lid}, 10),
          Matte(Vector3d::Constant(0.7), 0.35)};
}

// ---------------------------------------------------------------------------------------------
// Quadcopters: origin at the body centre (their centre of mass), rotors up, nose along +x.

Asset Quad1() {
  // A 250-class racer: X layout, 0.25 m motor to motor, 5-inch rotors, dark frame, red front arms.
  const Vector3d body = Rgb(35, 35, 40), red = Rgb(210, 30, 30), motor = Rgb(60, 60, 65);
  const Vector3d rotor = Rgb(170, 170, 175);
  const double arm_reach = 0.125, rotor_radius = 0.064;
  std::vector<Mesh> parts;
  parts.push_back(BoxAt({0.11, 0.06, 0.035}, Vector3d::Zero(), body));
  parts.push_back(BoxAt({0.025, 0.03, 0.025}, {0.065, 0, 0.004}, Rgb(240, 140, 20)));  // camera
  for (int arm = 0; arm < 4; ++arm) {
    const double angle = M_PI / 4 + arm * M_PI / 2;  // 45, 135, 225, 315 degrees
    const Vector3d direction(std::cos(angle), std::sin(angle), 0.0);
    const bool front = direction.x() > 0;
    parts.push_back(BoxAt({arm_reach, 0.016, 0.008}, 0.5 * arm_reach * direction,
                          front ? red : body, RotationZ(angle)));
    const Vector3d hub = arm_reach * direction;
    parts.push_back(CylinderAt(0.012, 0.02, hub + Vector3d(0, 0, 0.012), motor, 16));
    parts.push_back(CylinderAt(rotor_radius, 0.003, hub + Vector3d(0, 0, 0.0235), rotor, 32));
  }
  return {"quad1", Merged(parts), Matte(Vector3d::Constant(0.5), 0.3)};
}

Asset Quad2() {
  // A 350-class camera drone: + layout, 0.35 m motor to motor, 9-inch rotors, white body, blue
  // arms (the front one light blue) and two landing skids.
  const Vector3d white = Rgb(235, 235, 235), blue = Rgb(30, 80, 190), light_blue = Rgb(90, 170, 240);
  const Vector3d dark = Rgb(40, 40, 45), rotor = Rgb(200, 200, 205);
  const double arm_reach = 0.175, rotor_radius = 0.115;
  std::vector<Mesh> parts;
  parts.push_back(BoxAt({0.14, 0.14, 0.05}, Vector3d::Zero(), white));
  parts.push_back(BoxAt({0.08, 0.08, 0.02}, {-0.01, 0, 0.035}, blue));  // battery on top
  parts.push_back(CylinderAt(0.022, 0.03, {0.08, 0, -0.02}, dark, 16));  // gimbal camera
  for (int arm = 0; arm < 4; ++arm) {
    const double angle = arm * M_PI / 2;  // 0 is the nose
    const Vector3d direction(std::cos(angle), std::sin(angle), 0.0);
    parts.push_back(BoxAt({arm_reach - 0.06, 0.022, 0.014}, (0.5 * (arm_reach + 0.06)) * direction,
                          arm == 0 ? light_blue : blue, RotationZ(angle)));
    const Vector3d hub = arm_reach * direction;
    parts.push_back(CylinderAt(0.016, 0.025, hub + Vector3d(0, 0, 0.0125), dark, 16));
    parts.push_back(CylinderAt(rotor_radius, 0.003, hub + Vector3d(0, 0, 0.0265), rotor, 40));
  }
  for (int side = -1; side <= 1; side += 2) {
    const double y = 0.085 * side;
    parts.push_back(CylinderBetween({-0.13, y, -0.11}, {0.13, y, -0.11}, 0.006, dark, 12));
    for (int end = -1; end <= 1; end += 2) {
      parts.push_back(CylinderBetween({0.05 * end, 0.04 * side, -0.025},
                                      {0.07 * end, y, -0.11}, 0.005, dark, 10));
    }
  }
  return {"quad2", Merged(parts), Matte(Vector3d::Constant(0.5), 0.3)};
}

// ---------------------------------------------------------------------------------------------
// Dingo: 0.681 m long, 0.531 m wide (with the wheels), 0.274 m to the top of the sensor mast.

Asset Dingo(const std::string& colour_name, const Vector3d& colour) {
  const double length = 0.681, width = 0.531, height = 0.274;
  const double wheel_radius = 0.049, wheel_width = 0.04;  // dingo_description: r = 0.049 m
  const double chassis_width = width - 2 * wheel_width - 0.01;
  const Vector3d wheel = Rgb(30, 30, 30), hub = Rgb(120, 120, 120), plate = Rgb(90, 92, 96);
  const Vector3d black = Rgb(20, 20, 22);
  std::vector<Mesh> parts;
  // Chassis 0.03-0.13 m, with a grey bumper as its front 2 cm.
  const double chassis_back = -0.5 * length + 0.002;  // tail lights stand 2 mm proud of it
  parts.push_back(BoxAt({length - 0.022, chassis_width, 0.10}, {-0.009, 0, 0.08}, colour));
  parts.push_back(BoxAt({0.02, chassis_width - 0.02, 0.07}, {0.5 * length - 0.01, 0, 0.075},
                        Rgb(160, 160, 160)));
  // Red tail lights at the back, so front and back read differently.
  for (int side = -1; side <= 1; side += 2) {
    parts.push_back(BoxAt({0.008, 0.06, 0.02}, {chassis_back + 0.002, 0.15 * side, 0.105},
                          Rgb(220, 20, 20)));
  }
  // Differential drive wheels at mid-length, casters front and back.
  for (int side = -1; side <= 1; side += 2) {
    const double y = side * (0.5 * width - 0.5 * wheel_width);
    parts.push_back(CylinderAt(wheel_radius, wheel_width, {0, y, wheel_radius}, wheel, 28,
                               RotationX(M_PI / 2)));
    parts.push_back(CylinderAt(0.02, 0.004, {0, y + side * (0.5 * wheel_width - 0.002), wheel_radius},
                               hub, 16,
                               RotationX(M_PI / 2)));
  }
  for (int end = -1; end <= 1; end += 2) {
    parts.push_back(CylinderAt(0.015, 0.015, {end * 0.27, 0, 0.015}, wheel, 12, RotationX(M_PI / 2)));
  }
  // Top plate towards the back, sensor mast with a lidar at the front.
  parts.push_back(BoxAt({0.36, 0.34, 0.012}, {-0.08, 0, 0.136}, plate));
  parts.push_back(CylinderAt(0.018, 0.094, {0.22, 0, 0.13 + 0.047}, plate, 16));
  parts.push_back(CylinderAt(0.04, 0.05, {0.22, 0, height - 0.025}, black, 24));
  return {"dingo_" + colour_name, Merged(parts), Matte(Vector3d::Constant(0.5), 0.25)};
}

// ---------------------------------------------------------------------------------------------
// Scene pieces.

Asset RingGate() {
  // Inner opening 1.0 m across, tube radius 0.05 m, centre 1.5 m above the foot of its post.
  const double inner_radius = 0.5, tube = 0.05, centre_height = 1.5;
  const double major = inner_radius + tube;
  const int arcs = 16;
  std::vector<Mesh> parts;
  for (int arc = 0; arc < arcs; ++arc) {
    const double begin = 2 * M_PI * arc / arcs, end = 2 * M_PI * (arc + 1) / arcs;
    parts.push_back(Painted(Moved(TorusArc(major, tube, begin, end, 3, 12), {0, 0, centre_height}),
                            arc % 2 == 0 ? Rgb(255, 110, 0) : Rgb(250, 250, 250)));
  }
  const Vector3d post = Rgb(70, 70, 75);
  const double post_top = centre_height - major - tube + 0.01;
  parts.push_back(CylinderAt(0.035, post_top, {0, 0, 0.5 * post_top}, post, 16));
  parts.push_back(BoxAt({0.4, 0.4, 0.02}, {0, 0, 0.01}, post));
  return {"ring_gate", Merged(parts), Matte(Vector3d::Constant(0.5), 0.2)};
}

Asset Table() {
  // Top 1.2 x 0.8 x 0.04 m with its upper surface at z = 0, legs down to z = -0.75.
  const double height = 0.75, top = 0.04, leg = 0.05;
  const Vector3d wood = Rgb(176, 128, 82), legs = Rgb(120, 84, 52);
  std::vector<Mesh> parts;
  parts.push_back(BoxAt({1.2, 0.8, top}, {0, 0, -0.5 * top}, wood));
  for (int corner = 0; corner < 4; ++corner) {
    const double x = (corner % 2 == 0 ? 1 : -1) * (0.6 - 0.06);
    const double y = (corner / 2 == 0 ? 1 : -1) * (0.4 - 0.06);
    parts.push_back(BoxAt({leg, leg, height - top}, {x, y, -top - 0.5 * (height - top)}, legs));
  }
  return {"table", Merged(parts), Matte(Vector3d::Constant(0.6), 0.15)};
}

Asset Floor(const std::string& name, double size, int cells, const Vector3d& base, uint32_t seed) {
  return {name, SlabFloor(size, cells, base, 0.06, 0.7 * base, seed),
          Matte(Vector3d::Constant(0.5), 0.05)};
}

struct ProceduralEntry {
  const char* name;
  std::function<Asset()> make;
};

const std::vector<ProceduralEntry>& Registry() {
  static const std::vector<ProceduralEntry> registry = {
      {"foam_brick", FoamBrick},
      {"cracker_box", CrackerBox},
      {"sugar_box", SugarBox},
      {"tomato_soup_can", TomatoSoupCan},
      {"mustard_bottle", MustardBottle},
      {"tuna_fish_can", TunaFishCan},
      {"gelatin_box", GelatinBox},
      {"potted_meat_can", PottedMeatCan},
      {"quad1", Quad1},
      {"quad2", Quad2},
      {"dingo_black", [] { return Dingo("black", Rgb(28, 28, 30)); }},
      {"dingo_blue", [] { return Dingo("blue", Rgb(30, 80, 200)); }},
      {"dingo_purple", [] { return Dingo("purple", Rgb(115, 50, 165)); }},
      {"dingo_red", [] { return Dingo("red", Rgb(205, 30, 30)); }},
      {"dingo_teal", [] { return Dingo("teal", Rgb(0, 140, 140)); }},
      {"dingo_yellow", [] { return Dingo("yellow", Rgb(245, 205, 25)); }},
      {"ring_gate", RingGate},
      {"table", Table},
      {"factory_floor", [] { return Floor("factory_floor", 14.0, 14, Rgb(150, 150, 146), 11); }},
      {"lab_floor", [] { return Floor("lab_floor", 6.0, 12, Rgb(200, 200, 196), 12); }},
  };
  return registry;
}

std::string KnownNames() {
  std::string names;
  for (const ProceduralEntry& entry : Registry()) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

// ---------------------------------------------------------------------------------------------
// Franka Emika Panda.

const Vector3d kPandaWhite = Rgb(235, 235, 232);
const Vector3d kPandaDark = Rgb(45, 45, 50);
constexpr double kLinkRadius = 0.055;

// A white joint housing along the frame's z axis with a dark ring around its middle.
void AddJointHousing(std::vector<Mesh>& parts, double radius, double length) {
  parts.push_back(CylinderAt(radius, length, Vector3d::Zero(), kPandaWhite, 24));
  parts.push_back(CylinderAt(radius + 0.003, 0.012, Vector3d::Zero(), kPandaDark, 24));
}

// A capsule from `from` to `to` (a cylinder with rounded ends).
void AddCapsule(std::vector<Mesh>& parts, const Vector3d& from, const Vector3d& to, double radius) {
  if ((to - from).norm() < 1e-6) return;
  parts.push_back(CylinderBetween(from, to, radius, kPandaWhite, 20));
  parts.push_back(Painted(Moved(MakeUvSphere(radius, 16, 8), to), kPandaWhite));
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Asset MakeProceduralAsset(const std::string& name, const std::string& source) {
  for (const ProceduralEntry& entry : Registry()) {
    if (name == entry.name) return entry.make();
  }
  throw InputError(source, "", "unknown procedural asset \"" + name + "\"; expected one of: " +
                                   KnownNames());
}

std::vector<std::string> AssetLibrary::ProceduralNames() {
  std::vector<std::string> names;
  for (const ProceduralEntry& entry : Registry()) names.push_back(entry.name);
  return names;
}

Asset MakeObstacleBox(const Eigen::Vector3d& size, uint64_t seed) {
  if (!(size.allFinite() && size.minCoeff() > 0.0)) {
    throw std::invalid_argument("MakeObstacleBox: expected positive finite edge lengths");
  }
  // Industrial paints: safety yellow, safety orange, machine grey, hammer green, RAL blue, crate
  // brown, signal red.
  static const std::array<Vector3d, 7> kPalette = {
      Rgb(240, 190, 20), Rgb(235, 110, 20), Rgb(120, 125, 130), Rgb(60, 110, 70),
      Rgb(30, 80, 150),  Rgb(140, 95, 55),  Rgb(190, 35, 30)};
  Rng rng(DeriveSeed(seed, 0x0B57AC1E));
  const Vector3d colour = kPalette[rng.UniformInt(0, static_cast<int64_t>(kPalette.size()) - 1)];
  Material material = Matte(colour, 0.1);
  material.procedural.kind = ProceduralTexture::Kind::kStripes;
  material.procedural.axis = 2;
  material.procedural.color_a = colour;
  material.procedural.color_b = rng.Uniform() < 0.5 ? Vector3d(0.75 * colour) : Rgb(30, 30, 30);
  material.procedural.period = rng.Uniform(0.2, 0.6);
  return {"obstacle_box", Moved(MakeBox(size), Vector3d(0, 0, 0.5 * size.z())), material};
}

std::vector<Asset> MakePandaLinks() {
  const PandaJoints ready = PandaKinematics::ReadyJoints();
  const std::array<Rigid3d, 8> frames = PandaKinematics::LinkFrames(ready);
  std::vector<Asset> links;
  for (int i = 0; i < 7; ++i) {
    // Where frame i + 1 sits in frame i: the same at every joint angle.
    const Vector3d next = (frames[i].Inverse() * frames[i + 1]).translation;
    std::vector<Mesh> parts;
    AddJointHousing(parts, kLinkRadius + 0.005, 0.13);
    if (i == 0) {
      // Link 1 is the column from the base (0.14 m up) to joint 2 at 0.333 m.
      parts.push_back(CylinderBetween({0, 0, -0.2}, Vector3d::Zero(), kLinkRadius + 0.005,
                                      kPandaWhite, 24));
    }
    // Through the DH offsets: along x by `a` first, then along the rotated z by `d`.
    const Vector3d elbow(next.x(), 0.0, 0.0);
    AddCapsule(parts, Vector3d::Zero(), elbow, kLinkRadius);
    AddCapsule(parts, elbow, next, kLinkRadius);
    links.push_back({"panda_link" + std::to_string(i + 1), Merged(parts), Matte(kPandaWhite, 0.3)});
  }
  {
    // The flange and the Franka Hand, turned -45 degrees about the flange z axis: the hand body
    // spans z = 0.005-0.0584 m, where the fingers (MakePandaFinger) begin.
    const Matrix3d hand = RotationZ(-M_PI / 4);
    std::vector<Mesh> parts;
    parts.push_back(CylinderAt(0.045, 0.01, {0, 0, 0.0}, kPandaDark, 24));
    parts.push_back(CylinderAt(0.035, 0.012, {0, 0, 0.011}, kPandaWhite, 24));
    parts.push_back(BoxAt({0.06, 0.20, 0.0534}, {0, 0, 0.005 + 0.0267}, kPandaWhite, hand));
    parts.push_back(BoxAt({0.062, 0.04, 0.01}, {0, 0, 0.05}, kPandaDark, hand));  // finger slide
    links.push_back({"panda_hand", Merged(parts), Matte(kPandaWhite, 0.3)});
  }
  {
    // The base (link 0): a rounded block with the cable outlet at its back.
    std::vector<Mesh> parts;
    parts.push_back(CylinderAt(0.11, 0.14, {0, 0, 0.07}, kPandaWhite, 32));
    parts.push_back(BoxAt({0.16, 0.2, 0.1}, {-0.09, 0, 0.05}, kPandaWhite));
    parts.push_back(CylinderAt(0.112, 0.012, {0, 0, 0.135}, kPandaDark, 32));
    parts.push_back(CylinderAt(0.02, 0.03, {-0.18, 0, 0.05}, kPandaDark, 12, RotationY(M_PI / 2)));
    links.push_back({"panda_link0", Merged(parts), Matte(kPandaWhite, 0.3)});
  }
  return links;
}

Asset MakePandaFinger() {
  // Tool-centre-point frame of a closed hand: the pad's inner face at y = 0 facing -y, its tip at
  // z = 0, the pad 0.02 (x) x 0.018 (y) x 0.045 (z) m, reaching back to z = -0.045 (the hand).
  const Vector3d size(0.02, 0.018, 0.045);
  Mesh finger = Moved(MakeBox(size), Vector3d(0, 0.5 * size.y(), -0.5 * size.z()));
  return {"panda_finger", finger, Matte(Rgb(55, 55, 60), 0.2)};
}

const std::vector<std::string>& PandaPartNames() {
  static const std::vector<std::string> names = {"panda_link0", "panda_link1", "panda_link2", "panda_link3",
                                                 "panda_link4", "panda_link5", "panda_link6", "panda_link7",
                                                 "panda_hand",  "panda_finger"};
  return names;
}

bool PandaAssetFromDescription(const std::string& name, Rigid3d& asset_from_description) {
  const std::vector<std::string>& names = PandaPartNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) return false;
  asset_from_description = Rigid3d();
  if (name == "panda_hand") {
    // franka_robot.xacro: panda_hand is panda_link8 (the flange) turned by rpy (0, 0, -pi/4).
    asset_from_description = Rigid3d(RotationZ(-M_PI / 4), Vector3d::Zero());
  } else if (name == "panda_finger") {
    // franka_hand.xacro: the finger frame lies 0.0584 m along the hand's z, the tool centre point
    // 0.1034 m: the finger frame is 0.045 m behind the TCP frame MakePandaFinger uses.
    asset_from_description = Rigid3d(Matrix3d::Identity(), Vector3d(0, 0, -0.045));
  }
  return true;
}

// ---------------------------------------------------------------------------------------------

namespace {

constexpr const char* kMeshExtensions[] = {".ply", ".obj", ".glb", ".gltf", ".stl", ".dae"};

// A replacing mesh of a Panda part must come within this distance of its link frame's origin (the
// joint the link turns about; the hand's flange; the finger's base), as every link mesh of a robot
// description does (franka_description's link7.dae starts 0.052 m above its frame): a mesh
// exported in the robot's base frame, or about another origin, does not.
constexpr double kPandaFrameTolerance = 0.1;

// The procedural asset called `name`: a registry entry or a Panda part; nothing for other names.
std::optional<Asset> ProceduralOrPandaPart(const std::string& name) {
  for (const ProceduralEntry& entry : Registry()) {
    if (name == entry.name) return entry.make();
  }
  if (name == "panda_finger") return MakePandaFinger();
  for (Asset& link : MakePandaLinks()) {
    if (link.name == name) return std::move(link);
  }
  return std::nullopt;
}

std::string PandaPartList() {
  std::string list;
  for (const std::string& name : PandaPartNames()) list += (list.empty() ? "" : ", ") + name;
  return list;
}
constexpr const char* kSidecarSuffix = ".asset.json";

// DIR/NAME.ext for the first extension that exists, or empty.
std::filesystem::path MeshFileOf(const std::filesystem::path& folder, const std::string& name) {
  std::error_code error;
  for (const char* extension : kMeshExtensions) {
    const std::filesystem::path path = folder / (name + extension);
    if (std::filesystem::is_regular_file(path, error)) return path;
  }
  return {};
}

std::string FormatMetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, metres >= 1.0 ? "%.1f m" : "%.3f m", metres);
  return text;
}

}  // namespace

AssetLibrary::AssetLibrary(std::filesystem::path assets_dir, MeshLoadOptions file_options)
    : assets_dir_(std::move(assets_dir)), file_options_(std::move(file_options)) {
  file_options_.Check();
  std::error_code error;
  if (!assets_dir_.empty() && !std::filesystem::is_directory(assets_dir_, error)) {
    throw InputError(assets_dir_.string(), "--assets", "expected an existing folder of mesh files");
  }
  if (!assets_dir_.empty()) ReadAssetsDir();
}

void AssetLibrary::ReadAssetsDir() {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path map_path = assets_dir_ / "assets.json";
  const bool has_map = fs::is_regular_file(map_path, error);
  if (has_map) {
    const nlohmann::json document = ReadJsonFile(map_path);
    const JsonReader root(document, map_path.string());
    root.ExpectObject();
    for (const auto& item : document.items()) {
      dir_specs_[item.key()] = Binding{ParseAssetSpec(root[item.key()], assets_dir_), true};
    }
  }
  // Sidecars in name order, so that errors do not depend on the directory's order.
  std::vector<fs::path> sidecars;
  for (const fs::directory_entry& entry : fs::directory_iterator(assets_dir_, error)) {
    const std::string file = entry.path().filename().string();
    const size_t suffix = std::string(kSidecarSuffix).size();
    if (file.size() > suffix && file.compare(file.size() - suffix, suffix, kSidecarSuffix) == 0) {
      sidecars.push_back(entry.path());
    }
  }
  std::sort(sidecars.begin(), sidecars.end());
  for (const fs::path& sidecar : sidecars) {
    const std::string file = sidecar.filename().string();
    const std::string name = file.substr(0, file.size() - std::string(kSidecarSuffix).size());
    if (dir_specs_.count(name) != 0) {
      throw InputError(sidecar.string(), "", "expected one spec per asset name (" + name + " is also in " +
                                                 map_path.string() + ")");
    }
    const nlohmann::json document = ReadJsonFile(sidecar);
    const fs::path mesh = MeshFileOf(assets_dir_, name);
    if (mesh.empty() && document.is_object() && !document.contains("mesh") && !document.contains("parts") &&
        !document.contains("bop_models")) {
      throw InputError(sidecar.string(), "", "expected a mesh " + name + ".ply/.obj/.glb/.gltf/.stl/.dae beside it, "
                                             "or one of mesh, parts or bop_models in it");
    }
    dir_specs_[name] = Binding{ParseAssetSpec(JsonReader(document, sidecar.string()), assets_dir_, mesh), true};
  }
  if (!has_map && (fs::is_regular_file(assets_dir_ / "models_info.json", error) ||
                   fs::is_regular_file(assets_dir_ / "models" / "models_info.json", error))) {
    throw InputError(assets_dir_.string(), "--assets",
                     "expected an assets.json naming its models for a BOP models folder (e.g. {\"cracker_box\": "
                     "{\"bop_models\": \".\", \"obj_id\": 2}}): its files obj_NNNNNN.ply are named after no asset");
  }
}

void AssetLibrary::CheckNothingIgnored() const {
  std::string names;
  for (const std::string& name : asked_) names += (names.empty() ? "" : ", ") + name;
  for (const auto& [name, binding] : specs_) {
    if (asked_.count(name) != 0) continue;
    std::string expected = "expected the name of an asset this benchmark uses (" + name + " is not used; the names used: " +
                           names + ")";
    const std::vector<std::string>& parts = PandaPartNames();
    if (name.rfind("panda_", 0) == 0 && std::find(parts.begin(), parts.end(), name) == parts.end()) {
      expected = "expected one of the Panda's parts (" + PandaPartList() + "), not " + name + "; the names used: " + names;
    }
    throw InputError(binding.spec.source, "", expected);
  }
  if (assets_dir_.empty() || asked_.empty() || loaded_from_dir_ > 0) return;
  throw InputError(assets_dir_.string(), "--assets",
                   "expected mesh files named after the assets the benchmark uses (NAME.ply/.obj/.glb/.gltf/.stl/.dae, "
                   "NAME.asset.json or an assets.json entry), but none of its files is; the names used: " + names);
}

nlohmann::json AssetLibrary::Records() const {
  nlohmann::json records = nlohmann::json::object();
  for (const auto& [name, record] : records_) records[name] = record;
  return records;
}

void AssetLibrary::AddSpec(const std::string& name, const AssetSpec& spec, const std::string& source) {
  const auto bound = specs_.find(name);
  if (bound != specs_.end() && bound->second.spec.source != spec.source) {
    throw InputError(source, "assets." + name, "expected one spec per asset name (also " +
                                                   bound->second.spec.source + ")");
  }
  if (bound == specs_.end() && cache_.count(name) != 0) {
    throw InputError(source, "assets." + name, "expected the entry before the asset is first used");
  }
  specs_[name] = Binding{spec, false};
}

const Asset& AssetLibrary::Get(const std::string& name, const std::string& source) {
  asked_.insert(name);
  const auto cached = cache_.find(name);
  if (cached != cache_.end()) return cached->second;
  std::optional<Binding> binding;
  if (const auto spec = specs_.find(name); spec != specs_.end()) {
    binding = spec->second;
  } else if (const auto dir_spec = dir_specs_.find(name); dir_spec != dir_specs_.end()) {
    binding = dir_spec->second;
  } else if (!assets_dir_.empty()) {
    const std::filesystem::path path = MeshFileOf(assets_dir_, name);
    if (!path.empty()) binding = Binding{PlainAssetSpec(path, file_options_), true};
  }
  if (binding) {
    LoadedAssetMesh loaded = LoadAssetSpec(binding->spec);
    if (const std::optional<Asset> built = ProceduralOrPandaPart(name)) {
      const double procedural = BoundingBox(built->mesh.vertices).diagonal().norm();
      const double file = BoundingBox(loaded.mesh.vertices).diagonal().norm();
      if (!(file <= kSizeFactor * procedural && file >= procedural / kSizeFactor)) {
        throw InputError(binding->spec.source, name,
                         "expected a mesh about the size of the procedural " + name + " (" + FormatMetres(procedural) +
                             " across its bounding box, within a factor of 5), not " + FormatMetres(file) +
                             "; set its units (\"units\": \"mm\", \"cm\", \"in\" or metres per file unit) in its "
                             "assets entry or " + name + ".asset.json");
      }
    }
    Rigid3d asset_from_description;
    if (PandaAssetFromDescription(name, asset_from_description)) {
      const double away = BoundingBox(loaded.mesh.vertices).exteriorDistance(Eigen::Vector3d::Zero());
      if (away > kPandaFrameTolerance) {
        throw InputError(binding->spec.source, "",
                         "expected a mesh in the frame of the robot description's " + name +
                             " (its origin, the joint the link turns about, within " + FormatMetres(kPandaFrameTolerance) +
                             " of the mesh), but the mesh lies " + FormatMetres(away) +
                             " from it; docs/scenarios.md, \"Franka Emika Panda\", gives every part's frame");
      }
      loaded.mesh = TransformedMesh(loaded.mesh, asset_from_description.rotation, asset_from_description.translation);
      const Eigen::Vector3d& t = asset_from_description.translation;
      const double yaw = std::atan2(asset_from_description.rotation(1, 0), asset_from_description.rotation(0, 0));
      loaded.record["asset_from_description"] = {{"translation", {t.x(), t.y(), t.z()}},
                                                 {"yaw_deg", yaw * 180.0 / M_PI}};
    }
    if (binding->from_dir) ++loaded_from_dir_;
    records_[name] = loaded.record;
    Asset asset{name, std::move(loaded.mesh), Material()};
    return cache_.emplace(name, std::move(asset)).first->second;
  }
  if (std::optional<Asset> built = ProceduralOrPandaPart(name)) {
    records_[name] = {{"source", "procedural"}};
    return cache_.emplace(name, std::move(*built)).first->second;
  }
  std::string expected = "unknown asset \"" + name + "\"; expected one of: " + KnownNames();
  if (!assets_dir_.empty()) {
    expected += ", or a file " + name + ".ply/.obj/.glb/.gltf/.stl/.dae in " + assets_dir_.string();
  }
  throw InputError(source, "", expected);
}

}  // namespace rrbench
