#include "tracker/refine/viewpoint_model.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/primitive_meshes.h"
#include "dataset/core/random.h"
#include "dataset/core/atomic_file.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

ViewpointModelOptions SmallOptions() {
  ViewpointModelOptions options;
  options.n_divides = 1;
  options.image_size = 96;
  options.n_contour_points = 40;
  options.n_surface_points = 40;
  options.surface_sample_count = 2000;
  return options;
}

TEST_CASE("GeodesicSphere has 10 * 4^n + 2 unit vertices", "[viewpoint_model]") {
  for (int n = 0; n <= 3; ++n) {
    const std::vector<Eigen::Vector3d> vertices = GeodesicSphere(n);
    CHECK(vertices.size() == static_cast<size_t>(10 * std::pow(4, n) + 2));
    for (const Eigen::Vector3d& v : vertices) CHECK(v.norm() == Approx(1.0));
  }
}

TEST_CASE("Viewpoint model points lie on the mesh and face their view", "[viewpoint_model]") {
  const Eigen::Vector3d size(0.1, 0.06, 0.04);
  const ViewpointModel model = ViewpointModel::Build(MakeBox(size), SmallOptions());
  REQUIRE(model.views().size() == 42);
  for (const ModelView& view : model.views()) {
    REQUIRE_FALSE(view.contour_points.empty());
    REQUIRE_FALSE(view.surface_points.empty());
    for (size_t i = 0; i < view.surface_points.size(); ++i) {
      const Eigen::Vector3d& p = view.surface_points[i];
      // On the box surface: one coordinate at its half extent.
      const Eigen::Vector3d distance_to_face = (p.cwiseAbs() - 0.5 * size).cwiseAbs();
      CHECK(distance_to_face.minCoeff() < 1e-6);
      const Eigen::Vector3d to_camera = 0.8 * view.direction_in_obj - p;
      CHECK(view.surface_normals[i].dot(to_camera.normalized()) > 0.19);
    }
    for (size_t i = 0; i < view.contour_points.size(); ++i) {
      // Silhouette points of a box are on its edges: two coordinates at their half extent.
      const Eigen::Vector3d d = (view.contour_points[i].cwiseAbs() - 0.5 * size).cwiseAbs();
      int on = 0;
      for (int axis = 0; axis < 3; ++axis) on += d[axis] < 1e-5;
      CHECK(on >= 2);
      CHECK(std::abs(view.contour_normals[i].dot(view.direction_in_obj)) < 1e-6);
      CHECK(view.contour_normals[i].norm() == Approx(1.0));
    }
  }
}

TEST_CASE("A contour point stays a silhouette point only while its edge is one", "[viewpoint_model]") {
  // A box's contour points are on sharp edges: seen from their own view, one triangle of the
  // edge faces the camera and one faces away; seen from the opposite side, the facing one
  // turns away and the edge is no silhouette edge any more. A sphere's limb is always kept.
  const ViewpointModelOptions options = SmallOptions();
  const ViewpointModel box = ViewpointModel::Build(MakeBox({0.1, 0.06, 0.04}), options);
  int kept = 0, dropped = 0;
  for (const ModelView& view : box.views()) {
    const Eigen::Vector3d camera = box.center_in_obj() + options.sphere_radius * view.direction_in_obj;
    const Eigen::Vector3d opposite = box.center_in_obj() - options.sphere_radius * view.direction_in_obj;
    for (size_t i = 0; i < view.contour_points.size(); ++i) {
      CHECK(view.contour_front_normals[i].norm() == Approx(1.0));
      CHECK(view.contour_back_normals[i].norm() == Approx(1.0));
      kept += view.IsSilhouetteFrom(i, camera);
      dropped += !view.IsSilhouetteFrom(i, opposite);
    }
  }
  const int total = [&] {
    int n = 0;
    for (const ModelView& view : box.views()) n += static_cast<int>(view.contour_points.size());
    return n;
  }();
  CHECK(kept == total);
  CHECK(dropped == total);

  const ViewpointModel sphere = ViewpointModel::Build(MakeUvSphere(0.05, 32, 16), options);
  for (const ModelView& view : sphere.views()) {
    for (size_t i = 0; i < view.contour_points.size(); ++i) {
      CHECK(view.IsSilhouetteFrom(i, sphere.center_in_obj() - view.direction_in_obj));
    }
  }
}

TEST_CASE("ClosestViewIndex finds the view of largest dot product", "[viewpoint_model]") {
  const ViewpointModel model = ViewpointModel::Build(MakeUvSphere(0.05, 16, 8), SmallOptions());
  Rng rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d direction = rng.UnitVector();
    const int index = model.ClosestViewIndex(2.0 * direction);
    for (const ModelView& view : model.views()) {
      CHECK(view.direction_in_obj.dot(direction) <=
            model.views()[index].direction_in_obj.dot(direction) + 1e-12);
    }
  }
}

TEST_CASE("The viewpoint-model cache is reused, and rebuilt when the mesh or a parameter changes",
          "[viewpoint_model]") {
  testing::TemporaryDirectory directory;
  const std::filesystem::path cache = directory.path() / "box.vpm";
  const Mesh box = MakeBox({0.1, 0.06, 0.04});
  const ViewpointModelOptions options = SmallOptions();
  bool built = false;
  const ViewpointModel first = LoadOrBuildViewpointModel(box, options, cache, &built);
  CHECK(built);
  REQUIRE(std::filesystem::exists(cache));
  const ViewpointModel again = LoadOrBuildViewpointModel(box, options, cache, &built);
  CHECK_FALSE(built);
  // The loaded model is the built one, number for number (tracking must not depend on whether
  // the cache existed).
  CHECK(again.center_in_obj() == first.center_in_obj());
  CHECK(again.bounding_radius() == first.bounding_radius());
  REQUIRE(again.views().size() == first.views().size());
  int differences = 0;
  for (size_t v = 0; v < first.views().size(); ++v) {
    const ModelView& a = again.views()[v];
    const ModelView& b = first.views()[v];
    CHECK(a.direction_in_obj == b.direction_in_obj);
    differences += a.contour_points != b.contour_points;
    differences += a.contour_normals != b.contour_normals;
    differences += a.contour_front_normals != b.contour_front_normals;
    differences += a.contour_back_normals != b.contour_back_normals;
    differences += a.surface_points != b.surface_points;
    differences += a.surface_normals != b.surface_normals;
  }
  CHECK(differences == 0);

  SECTION("a changed mesh") {
    Mesh moved = box;
    moved.vertices[0].x() += 1e-4;
    CHECK(MeshHash(moved) != MeshHash(box));
    LoadOrBuildViewpointModel(moved, options, cache, &built);
    CHECK(built);
    LoadOrBuildViewpointModel(moved, options, cache, &built);
    CHECK_FALSE(built);
  }
  SECTION("a changed parameter") {
    ViewpointModelOptions other = options;
    other.n_contour_points = 41;
    LoadOrBuildViewpointModel(box, other, cache, &built);
    CHECK(built);
  }
  SECTION("a truncated file") {
    const std::string bytes = ReadFileToString(cache);
    WriteFileAtomically(cache, bytes.substr(0, bytes.size() / 2));
    LoadOrBuildViewpointModel(box, options, cache, &built);
    CHECK(built);
  }
}

TEST_CASE("ViewpointModelOptions::Check rejects bad values", "[viewpoint_model]") {
  ViewpointModelOptions options;
  options.n_divides = 9;
  CHECK_THROWS(options.Check());
  options = {};
  options.image_size = 8;
  CHECK_THROWS(options.Check());
}

}  // namespace
}  // namespace rrbench
