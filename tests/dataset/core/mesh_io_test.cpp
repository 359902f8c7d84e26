#include "dataset/core/mesh_io.h"

#include <assimp/Importer.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "dataset/core/rigid3.h"
#include "dataset/test_meshes.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

using testing::TemporaryDirectory;

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream << text;
  REQUIRE(stream.good());
}

// Appends `value` as the bytes of type T in the requested byte order.
template <typename T>
void Append(std::string& bytes, double value, bool big_endian) {
  const T typed = static_cast<T>(value);
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &typed, sizeof(T));
  const uint16_t probe = 1;
  const bool host_little_endian = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  if (big_endian == host_little_endian) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  }
  bytes.append(reinterpret_cast<const char*>(raw), sizeof(T));
}

// The five-vertex, two-face mesh every PLY reader test reads. Vertex 4 duplicates vertex 0 and
// vertex 3 is used only by the quad, so the reader must keep the list as it is.
struct PlyFixture {
  std::vector<Eigen::Vector3d> positions = {
      {0.5, -1.25, 2.0}, {10.0, 0.0, 0.0}, {10.0, 20.0, 0.0}, {0.0, 20.0, 3.0}, {0.5, -1.25, 2.0}};
  std::vector<Eigen::Vector3d> normals = {
      {0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {0, -1, 0}};
  std::vector<std::array<int, 3>> colors = {
      {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}, {128, 64, 32}};
  std::vector<Eigen::Vector2d> uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.25, 0.75}};
  std::vector<std::vector<int>> faces = {{0, 1, 2, 3}, {1, 4, 2}};
  std::vector<Eigen::Vector3i> triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}};
};

std::string AsciiPly(const PlyFixture& fixture) {
  std::ostringstream text;
  text << "ply\nformat ascii 1.0\ncomment made by a test\nobj_info nothing\n"
       << "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
       << "property float nx\nproperty float ny\nproperty float nz\n"
       << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
       << "property float texture_u\nproperty float texture_v\n"
       << "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < 5; ++i) {
    const auto& p = fixture.positions[i];
    const auto& n = fixture.normals[i];
    const auto& c = fixture.colors[i];
    text << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << n.x() << ' ' << n.y() << ' ' << n.z()
         << ' ' << c[0] << ' ' << c[1] << ' ' << c[2] << " 255 " << fixture.uvs[i].x() << ' '
         << fixture.uvs[i].y() << '\n';
  }
  for (const auto& face : fixture.faces) {
    text << face.size();
    for (int index : face) text << ' ' << index;
    text << '\n';
  }
  return text.str();
}

// The same mesh in a binary PLY with other property types and names, an extra vertex property,
// an extra face property after the index list, and an extra element to skip.
std::string BinaryPly(const PlyFixture& fixture, bool big_endian) {
  std::string header = std::string("ply\nformat ") +
                       (big_endian ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" +
                       "comment TextureFile\n"  // a TextureFile comment without a name is ignored
                       "element vertex 5\nproperty double x\nproperty double y\n"
                       "property float quality\nproperty double z\n"
                       "property float nx\nproperty float ny\nproperty float nz\n"
                       "property float red\nproperty float green\nproperty float blue\n"
                       "property float s\nproperty float t\n"
                       "element face 2\nproperty list uint uint vertex_index\nproperty uchar flags\n"
                       "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  std::string body;
  for (size_t i = 0; i < 5; ++i) {
    Append<double>(body, fixture.positions[i].x(), big_endian);
    Append<double>(body, fixture.positions[i].y(), big_endian);
    Append<float>(body, 42.0, big_endian);
    Append<double>(body, fixture.positions[i].z(), big_endian);
    for (int k = 0; k < 3; ++k) Append<float>(body, fixture.normals[i][k], big_endian);
    for (int k = 0; k < 3; ++k) Append<float>(body, fixture.colors[i][k] / 255.0, big_endian);
    Append<float>(body, fixture.uvs[i].x(), big_endian);
    Append<float>(body, fixture.uvs[i].y(), big_endian);
  }
  for (const auto& face : fixture.faces) {
    Append<uint32_t>(body, static_cast<double>(face.size()), big_endian);
    for (int index : face) Append<uint32_t>(body, index, big_endian);
    Append<uint8_t>(body, 7, big_endian);
  }
  Append<int32_t>(body, 0, big_endian);
  Append<int32_t>(body, 1, big_endian);
  return header + body;
}

void RequireFixtureMesh(const Mesh& mesh, const PlyFixture& fixture, double color_tolerance) {
  REQUIRE(mesh.vertices.size() == 5);
  for (size_t i = 0; i < 5; ++i) {
    CHECK(mesh.vertices[i] == fixture.positions[i]);  // exact, in the file's order
    CHECK((mesh.normals[i] - fixture.normals[i]).norm() < 1e-12);
    for (int k = 0; k < 3; ++k) {
      CHECK(std::abs(mesh.colors[i][k] - fixture.colors[i][k] / 255.0) <= color_tolerance);
    }
    CHECK((mesh.uvs[i] - fixture.uvs[i]).norm() < 1e-7);
  }
  REQUIRE(mesh.triangles.size() == fixture.triangles.size());
  for (size_t i = 0; i < fixture.triangles.size(); ++i) {
    CHECK(mesh.triangles[i] == fixture.triangles[i]);
  }
  CHECK(mesh.texture.empty());
}

// Whether `message` names `path` and stays on one line.
bool NamesFile(const std::string& message, const std::filesystem::path& path) {
  return message.find(path.string()) != std::string::npos &&
         message.find('\n') == std::string::npos;
}

void RequireInputErrorNaming(const std::filesystem::path& path, const std::filesystem::path& named,
                             const MeshLoadOptions& options = {}) {
  try {
    LoadMesh(path, options);
    FAIL("LoadMesh accepted " << path);
  } catch (const InputError& error) {
    INFO(error.what());
    CHECK(NamesFile(error.what(), named));
  }
}

std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string encoded;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t word = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int shift = 18; shift >= 0; shift -= 6) encoded += kAlphabet[(word >> shift) & 63];
  }
  if (i < bytes.size()) {
    uint32_t word = uint8_t(bytes[i]) << 16;
    if (i + 1 < bytes.size()) word |= uint8_t(bytes[i + 1]) << 8;
    encoded += kAlphabet[(word >> 18) & 63];
    encoded += kAlphabet[(word >> 12) & 63];
    encoded += i + 1 < bytes.size() ? kAlphabet[(word >> 6) & 63] : '=';
    encoded += '=';
  }
  return encoded;
}

// Whether every point of `loaded` is one of `expected` and every expected point is loaded.
bool SamePointSet(const std::vector<Eigen::Vector3d>& loaded,
                  const std::vector<Eigen::Vector3d>& expected, double tolerance) {
  std::vector<bool> seen(expected.size(), false);
  for (const Eigen::Vector3d& point : loaded) {
    bool found = false;
    for (size_t j = 0; j < expected.size(); ++j) {
      if ((point - expected[j]).norm() <= tolerance) {
        seen[j] = true;
        found = true;
      }
    }
    if (!found) return false;
  }
  return std::all_of(seen.begin(), seen.end(), [](bool value) { return value; });
}

TEST_CASE("LoadMesh reads an ASCII PLY with the vertex list exactly as in the file", "[mesh_io]") {
  TemporaryDirectory dir;
  const PlyFixture fixture;
  WriteText(dir / "model.ply", AsciiPly(fixture));
  RequireFixtureMesh(LoadMesh(dir / "model.ply"), fixture, 1e-12);
}

TEST_CASE("LoadMesh reads binary PLY in both byte orders like the ASCII file", "[mesh_io]") {
  TemporaryDirectory dir;
  const PlyFixture fixture;
  const bool big_endian = GENERATE(false, true);
  INFO("big endian: " << big_endian);
  WriteText(dir / "model.PLY", BinaryPly(fixture, big_endian));
  RequireFixtureMesh(LoadMesh(dir / "model.PLY"), fixture, 1e-7);
}

TEST_CASE("LoadMesh accepts the u v texture coordinate names and CRLF headers", "[mesh_io]") {
  TemporaryDirectory dir;
  WriteText(dir / "uv.ply",
            "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
            "property float z\r\nproperty float u\r\nproperty float v\r\nelement face 1\r\n"
            "property list uchar uint vertex_indices\r\nend_header\r\n"
            "0 0 0 0.1 0.2\r\n1 0 0 0.3 0.4\r\n0 1 0 +0.5 6e-1\r\n3 0 1 2\r\n");
  const Mesh mesh = LoadMesh(dir / "uv.ply");
  REQUIRE(mesh.uvs.size() == 3);
  CHECK((mesh.uvs[2] - Eigen::Vector2d(0.5, 0.6)).norm() < 1e-7);
  CHECK(mesh.colors.empty());
  REQUIRE(mesh.normals.size() == 3);
  CHECK((mesh.normals[0] - Eigen::Vector3d::UnitZ()).norm() < 1e-12);  // computed
}

TEST_CASE("LoadMesh scales to metres and turns the up axis into +z with a proper rotation",
          "[mesh_io]") {
  TemporaryDirectory dir;
  // Three vertices on the axes, each with its own position as normal.
  WriteText(dir / "axes.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "1 0 0 1 0 0\n0 1 0 0 1 0\n0 0 1 0 0 1\n3 0 1 2\n");
  struct Case {
    std::string up_axis;
    Eigen::Vector3d up_in_file;
  };
  for (const Case& test_case : {Case{"z", Eigen::Vector3d::UnitZ()}, Case{"y", Eigen::Vector3d::UnitY()},
                                Case{"x", Eigen::Vector3d::UnitX()}}) {
    INFO("up axis " << test_case.up_axis);
    MeshLoadOptions options;
    options.scale_to_metres = 0.001;
    options.up_axis = test_case.up_axis;
    const Mesh mesh = LoadMesh(dir / "axes.ply", options);
    Eigen::Matrix3d obj_from_file;  // column k is the image of file axis k
    for (int k = 0; k < 3; ++k) obj_from_file.col(k) = mesh.vertices[k] / 0.001;
    CHECK(IsRotation(obj_from_file, 1e-12));
    CHECK((obj_from_file * test_case.up_in_file - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
    if (test_case.up_axis == "y") CHECK((obj_from_file.col(0) - Eigen::Vector3d::UnitX()).norm() < 1e-12);
    for (int k = 0; k < 3; ++k) {
      CHECK((mesh.normals[k] - obj_from_file.col(k)).norm() < 1e-12);  // rotated, not scaled
    }
  }
}

TEST_CASE("LoadMesh computes outward unit normals when the file has none", "[mesh_io]") {
  TemporaryDirectory dir;
  Mesh box = testing::BoxMesh({0.03, 0.02, 0.01});
  ComputeVertexNormals(box);
  std::ostringstream text;
  text << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
          "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : box.vertices) text << v.x() * 1000 << ' ' << v.y() * 1000 << ' ' << v.z() * 1000 << '\n';
  for (const auto& t : box.triangles) text << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  WriteText(dir / "box.ply", text.str());
  MeshLoadOptions options;
  options.scale_to_metres = 0.001;
  const Mesh mesh = LoadMesh(dir / "box.ply", options);
  REQUIRE(mesh.normals.size() == 8);
  const Eigen::Vector3d centre(0.015, 0.01, 0.005);
  for (size_t i = 0; i < 8; ++i) {
    CHECK(std::abs(mesh.normals[i].norm() - 1.0) < 1e-12);
    CHECK(mesh.normals[i].dot(mesh.vertices[i] - centre) > 0.0);
    CHECK((mesh.normals[i] - box.normals[i]).norm() < 1e-9);
  }
}

Mesh RandomMesh(Rng& rng, int vertex_count, int triangle_count) {
  Mesh mesh;
  for (int i = 0; i < vertex_count; ++i) {
    mesh.vertices.emplace_back(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
    mesh.normals.push_back(rng.UnitVector());
    mesh.colors.emplace_back(rng.Uniform(), rng.Uniform(), rng.Uniform());
    mesh.uvs.emplace_back(rng.Uniform(), rng.Uniform());
  }
  for (int i = 0; i < triangle_count; ++i) {
    const int a = static_cast<int>(rng.UniformInt(0, vertex_count - 1));
    const int b = static_cast<int>(rng.UniformInt(0, vertex_count - 1));
    const int c = static_cast<int>(rng.UniformInt(0, vertex_count - 1));
    mesh.triangles.emplace_back(a, b, c);
  }
  return mesh;
}

TEST_CASE("WritePly then LoadMesh round-trips vertices, triangles, colours and UVs", "[mesh_io]") {
  TemporaryDirectory dir;
  Rng rng(11);
  const Mesh mesh = RandomMesh(rng, 300, 500);
  WritePly(mesh, dir / "models" / "obj_000001.ply");

  const std::string bytes = ReadFileToString(dir / "models" / "obj_000001.ply");
  const std::string expected_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 300\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property float texture_u\nproperty float texture_v\n"
      "element face 500\nproperty list uchar int vertex_indices\nend_header\n";
  REQUIRE(bytes.substr(0, expected_header.size()) == expected_header);
  CHECK(bytes.size() == expected_header.size() + 300 * (24 + 3 + 8) + 500 * 13);
  float first_x_in_mm;
  std::memcpy(&first_x_in_mm, bytes.data() + expected_header.size(), sizeof(float));
  CHECK(std::abs(first_x_in_mm - mesh.vertices[0].x() * 1000.0) < 1e-4);  // millimetres

  MeshLoadOptions options;
  options.scale_to_metres = 0.001;
  const Mesh loaded = LoadMesh(dir / "models" / "obj_000001.ply", options);
  REQUIRE(loaded.vertices.size() == mesh.vertices.size());
  REQUIRE(loaded.triangles == mesh.triangles);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    CHECK((loaded.vertices[i] - mesh.vertices[i]).norm() <= 2e-7 * mesh.vertices[i].norm());
    CHECK((loaded.normals[i] - mesh.normals[i]).norm() <= 1e-7);
    CHECK((loaded.colors[i] - mesh.colors[i]).cwiseAbs().maxCoeff() <= 0.5 / 255.0 + 1e-12);
    CHECK((loaded.uvs[i] - mesh.uvs[i]).cwiseAbs().maxCoeff() <= 1e-7);
  }
}

TEST_CASE("WritePly leaves out colours and UVs the mesh does not have and computes normals",
          "[mesh_io]") {
  TemporaryDirectory dir;
  const Mesh box = testing::BoxMesh({0.1, 0.2, 0.3});
  WritePly(box, dir / "box.ply");
  const std::string bytes = ReadFileToString(dir / "box.ply");
  CHECK(bytes.find("red") == std::string::npos);
  CHECK(bytes.find("texture_u") == std::string::npos);
  MeshLoadOptions options;
  options.scale_to_metres = 0.001;
  const Mesh loaded = LoadMesh(dir / "box.ply", options);
  CHECK(loaded.colors.empty());
  CHECK(loaded.uvs.empty());
  Mesh expected = box;
  ComputeVertexNormals(expected);
  REQUIRE(loaded.normals.size() == 8);
  for (size_t i = 0; i < 8; ++i) CHECK((loaded.normals[i] - expected.normals[i]).norm() < 1e-6);
}

TEST_CASE("A PLY's TextureFile comment loads the image beside it", "[mesh_io]") {
  TemporaryDirectory dir;
  Rng rng(12);
  Mesh mesh = RandomMesh(rng, 20, 10);
  cv::Mat texture(4, 6, CV_8UC3);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 6; ++col) texture.at<cv::Vec3b>(row, col) = cv::Vec3b(row * 50, col * 40, 200);
  }
  WriteImageAtomically(dir / "obj_000002.png", texture);
  WritePly(mesh, dir / "obj_000002.ply", "obj_000002.png");
  CHECK(ReadFileToString(dir / "obj_000002.ply").find("comment TextureFile obj_000002.png\n") !=
        std::string::npos);
  const Mesh loaded = LoadMesh(dir / "obj_000002.ply", {0.001, "z"});
  REQUIRE(loaded.texture.type() == CV_8UC3);
  REQUIRE(loaded.texture.size() == texture.size());
  CHECK(cv::norm(loaded.texture, texture, cv::NORM_INF) == 0.0);
}

// A unit cube with a texture atlas, as Blender and most tools export OBJ.
void WriteTexturedCubeObj(const TemporaryDirectory& dir, const cv::Mat& texture) {
  WriteImageAtomically(dir / "textures" / "cube.png", texture);
  WriteText(dir / "cube.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd textures/cube.png\n");
  WriteText(dir / "cube.obj",
            "# cube\nmtllib cube.mtl\n"
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
            "usemtl skin\n"
            "f 1/1 3/2 4/3 2/4\nf 5/1 6/2 8/3 7/4\nf 1/1 2/2 6/3 5/4\n"
            "f 3/1 7/2 8/3 4/4\nf 1/1 5/2 7/3 3/4\nf 2/1 4/2 8/3 6/4\n");
}

std::vector<Eigen::Vector3d> UnitCubeCorners() {
  return testing::BoxMesh({1, 1, 1}).vertices;
}

TEST_CASE("LoadMesh finds a texture whose name the material file writes with a trailing space", "[mesh_io]") {
  TemporaryDirectory dir;
  const cv::Mat texture(2, 2, CV_8UC3, cv::Scalar(40, 50, 60));
  WriteTexturedCubeObj(dir, texture);
  WriteText(dir / "cube.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd textures/cube.png \n");  // as the YCB objects' .mtl
  const Mesh mesh = LoadMesh(dir / "cube.obj");
  REQUIRE(mesh.texture.size() == texture.size());
  CHECK(cv::norm(mesh.texture, texture, cv::NORM_INF) == 0.0);
  // A name that names no file with or without the space is still an error naming it.
  std::filesystem::remove(dir / "textures" / "cube.png");
  RequireInputErrorNaming(dir / "cube.obj", dir / "textures" / "cube.png");
}

TEST_CASE("LoadMesh reads an OBJ with its material's texture through assimp", "[mesh_io]") {
  TemporaryDirectory dir;
  cv::Mat texture(2, 3, CV_8UC3, cv::Scalar(10, 20, 30));
  texture.at<cv::Vec3b>(1, 2) = cv::Vec3b(200, 100, 0);
  WriteTexturedCubeObj(dir, texture);
  const Mesh mesh = LoadMesh(dir / "cube.obj");
  CHECK(mesh.triangles.size() == 12);
  CHECK(SamePointSet(mesh.vertices, UnitCubeCorners(), 1e-12));
  REQUIRE(mesh.uvs.size() == mesh.vertices.size());
  for (const Eigen::Vector2d& uv : mesh.uvs) {
    CHECK(uv.minCoeff() >= 0.0);
    CHECK(uv.maxCoeff() <= 1.0);
  }
  REQUIRE(mesh.texture.size() == texture.size());
  CHECK(cv::norm(mesh.texture, texture, cv::NORM_INF) == 0.0);
  REQUIRE(mesh.normals.size() == mesh.vertices.size());
  CHECK(SurfaceArea(mesh) == Approx(6.0).epsilon(1e-12));
}

TEST_CASE("LoadMesh applies scale and up axis to assimp formats", "[mesh_io]") {
  TemporaryDirectory dir;
  WriteText(dir / "triangle.obj", "v 0 0 0\nv 2 0 0\nv 0 3 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\n"
                                  "f 1//1 2//2 3//3\n");
  const Mesh mesh = LoadMesh(dir / "triangle.obj", {0.01, "y"});
  const std::vector<Eigen::Vector3d> expected = {{0, 0, 0}, {0.02, 0, 0}, {0, 0, 0.03}};
  CHECK(SamePointSet(mesh.vertices, expected, 1e-12));
  REQUIRE(mesh.normals.size() == 3);
  for (const Eigen::Vector3d& normal : mesh.normals) {
    CHECK((normal - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);  // file +z turns into -y
  }
}

TEST_CASE("LoadMesh reads binary and ASCII STL through assimp", "[mesh_io]") {
  TemporaryDirectory dir;
  const std::vector<Eigen::Vector3d> corners = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::array<int, 3>> faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  auto face_normal = [&](const std::array<int, 3>& face) {
    return Eigen::Vector3d((corners[face[1]] - corners[face[0]])
                               .cross(corners[face[2]] - corners[face[0]])
                               .normalized());
  };
  SECTION("binary") {
    std::string bytes(80, ' ');
    Append<uint32_t>(bytes, 4, false);
    for (const auto& face : faces) {
      const Eigen::Vector3d normal = face_normal(face);
      for (int k = 0; k < 3; ++k) Append<float>(bytes, normal[k], false);
      for (int corner : face) {
        for (int k = 0; k < 3; ++k) Append<float>(bytes, corners[corner][k], false);
      }
      Append<uint16_t>(bytes, 0, false);
    }
    WriteText(dir / "tetra.stl", bytes);
  }
  SECTION("ascii") {
    std::ostringstream text;
    text << "solid tetra\n";
    for (const auto& face : faces) {
      const Eigen::Vector3d normal = face_normal(face);
      text << "facet normal " << normal.x() << ' ' << normal.y() << ' ' << normal.z()
           << "\nouter loop\n";
      for (int corner : face) {
        text << "vertex " << corners[corner].x() << ' ' << corners[corner].y() << ' '
             << corners[corner].z() << '\n';
      }
      text << "endloop\nendfacet\n";
    }
    text << "endsolid tetra\n";
    WriteText(dir / "tetra.stl", text.str());
  }
  const Mesh mesh = LoadMesh(dir / "tetra.stl", {0.5, "z"});
  CHECK(mesh.triangles.size() == 4);
  std::vector<Eigen::Vector3d> scaled;
  for (const auto& corner : corners) scaled.push_back(0.5 * corner);
  CHECK(SamePointSet(mesh.vertices, scaled, 1e-7));
  for (const Eigen::Vector3d& normal : mesh.normals) CHECK(std::abs(normal.norm() - 1.0) < 1e-6);
}

TEST_CASE("LoadMesh reads an ASCII glTF with an embedded buffer through assimp", "[mesh_io]") {
  if (!Assimp::Importer().IsExtensionSupported(".gltf")) {
    WARN("assimp was built without the glTF importer; skipping");
    return;
  }
  TemporaryDirectory dir;
  std::string buffer;
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float colors[] = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1};
  for (float value : positions) Append<float>(buffer, value, false);
  for (float value : colors) Append<float>(buffer, value, false);
  for (uint16_t index : {0, 1, 2}) Append<uint16_t>(buffer, index, false);
  Append<uint16_t>(buffer, 0, false);  // pad to 4 bytes
  REQUIRE(buffer.size() == 36 + 48 + 8);
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "indices": 2}]}],
    "buffers": [{"byteLength": 92, "uri": "data:application/octet-stream;base64,)" +
                           Base64(buffer) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 84, "byteLength": 6}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC4"},
      {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}]
  })";
  WriteText(dir / "triangle.gltf", gltf);
  const Mesh mesh = LoadMesh(dir / "triangle.gltf", {1.0, "y"});  // glTF is +y up
  REQUIRE(mesh.vertices.size() == 3);
  REQUIRE(mesh.triangles.size() == 1);
  REQUIRE(mesh.colors.size() == 3);
  // File vertex k at positions[3k..] with colour colors[4k..] lands at obj_from_file * position.
  const std::vector<Eigen::Vector3d> expected_positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  for (size_t i = 0; i < 3; ++i) {
    int match = -1;
    for (int k = 0; k < 3; ++k) {
      if ((mesh.vertices[i] - expected_positions[k]).norm() < 1e-12) match = k;
    }
    REQUIRE(match >= 0);
    const Eigen::Vector3d expected_color(colors[4 * match], colors[4 * match + 1], colors[4 * match + 2]);
    CHECK((mesh.colors[i] - expected_color).norm() < 1e-12);
  }
  CHECK(SamePointSet(mesh.vertices, {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, 1e-12));
}

TEST_CASE("LoadMesh merges the parts of a multi-material OBJ", "[mesh_io]") {
  TemporaryDirectory dir;
  WriteText(dir / "parts.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  WriteText(dir / "parts.obj",
            "mtllib parts.mtl\n"
            "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n"
            "o second\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 6 1 0\nusemtl blue\nf 4 5 7 6\n");
  const Mesh mesh = LoadMesh(dir / "parts.obj");
  REQUIRE(mesh.triangles.size() == 3);
  CHECK(mesh.vertices.size() == 7);
  double area = 0.0;
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[triangle[0]];
    const Eigen::Vector3d normal = (mesh.vertices[triangle[1]] - a).cross(mesh.vertices[triangle[2]] - a);
    CHECK(normal.z() > 0.0);  // winding kept
    area += 0.5 * normal.norm();
  }
  CHECK(area == Approx(0.5 + 1.0).epsilon(1e-12));
  // Indices of the second part were offset by the first part's vertex count.
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    const bool in_first = mesh.vertices[triangle[0]].x() < 2.0;
    for (int k = 0; k < 3; ++k) CHECK((mesh.vertices[triangle[k]].x() < 2.0) == in_first);
  }
}

TEST_CASE("LoadMesh keeps the colours of a file's differently coloured materials", "[mesh_io]") {
  // A robot description's link: white shells and black joints, no texture, no vertex colours.
  TemporaryDirectory dir;
  WriteText(dir / "parts.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  WriteText(dir / "parts.obj",
            "mtllib parts.mtl\n"
            "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n"
            "o second\nv 5 0 0\nv 6 0 0\nv 5 1 0\nusemtl blue\nf 4 5 6\n");
  const Mesh mesh = LoadMesh(dir / "parts.obj");
  REQUIRE(mesh.colors.size() == mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d expected = mesh.vertices[i].x() < 2.0 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 0, 1);
    CHECK((mesh.colors[i] - expected).norm() < 1e-6);
  }
  // One material colour for the whole file: no vertex colours (the asset's material decides).
  WriteText(dir / "one.mtl", "newmtl red\nKd 1 0 0\n");
  WriteText(dir / "one.obj", "mtllib one.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  CHECK(LoadMesh(dir / "one.obj").colors.empty());
}

TEST_CASE("LoadMesh reads a Collada file in its own coordinates and units, whatever its up_axis", "[mesh_io]") {
  if (!Assimp::Importer().IsExtensionSupported(".dae")) {
    WARN("assimp was built without the Collada importer; skipping");
    return;
  }
  // One triangle with a vertex 0.5 m up z, as a Z_UP robot description mesh is written (assimp
  // alone would turn it y-up), in centimetres (<unit meter="0.01">).
  const auto collada = [](const std::string& up_axis) {
    return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 10 0 0 0 0 50</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  };
  TemporaryDirectory dir;
  const std::vector<Eigen::Vector3d> expected = {{0, 0, 0}, {0.1, 0, 0}, {0, 0, 0.5}};
  for (const char* up_axis : {"Z_UP", "Y_UP"}) {
    INFO(up_axis);
    WriteText(dir / "link.dae", collada(up_axis));
    CHECK(SamePointSet(LoadMesh(dir / "link.dae").vertices, expected, 1e-6));
  }
  // The up_axis option turns it like any other file: y up makes file +z the mesh's -y.
  const std::vector<Eigen::Vector3d> turned = {{0, 0, 0}, {0.1, 0, 0}, {0, -0.5, 0}};
  CHECK(SamePointSet(LoadMesh(dir / "link.dae", {1.0, "+y"}).vertices, turned, 1e-6));
}

TEST_CASE("LoadMesh gives parts without vertex colours their material's colour", "[mesh_io]") {
  if (!Assimp::Importer().IsExtensionSupported(".gltf")) {
    WARN("assimp was built without the glTF importer; skipping");
    return;
  }
  // Two primitives: one with vertex colours (red), one without whose material is green. (OBJ
  // cannot express this: assimp's OBJ reader gives uncoloured vertices black once any has colour.)
  TemporaryDirectory dir;
  std::string buffer;
  for (float value : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) Append<float>(buffer, value, false);
  for (int i = 0; i < 3; ++i) {
    for (float value : {1.f, 0.f, 0.f, 1.f}) Append<float>(buffer, value, false);
  }
  for (float value : {5.f, 0.f, 0.f, 6.f, 0.f, 0.f, 5.f, 1.f, 0.f}) Append<float>(buffer, value, false);
  REQUIRE(buffer.size() == 120);
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "material": 0},
                               {"attributes": {"POSITION": 2}, "material": 1}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}},
                  {"pbrMetallicRoughness": {"baseColorFactor": [0, 0.5, 0, 1]}}],
    "buffers": [{"byteLength": 120, "uri": "data:application/octet-stream;base64,)" + Base64(buffer) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 84, "byteLength": 36}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC4"},
      {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3", "min": [5, 0, 0], "max": [6, 1, 0]}]
  })";
  WriteText(dir / "paint.gltf", gltf);
  const Mesh mesh = LoadMesh(dir / "paint.gltf");
  REQUIRE(mesh.vertices.size() == 6);
  REQUIRE(mesh.triangles.size() == 2);
  REQUIRE(mesh.colors.size() == 6);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d expected = mesh.vertices[i].x() < 2.0 ? Eigen::Vector3d(1, 0, 0)
                                                               : Eigen::Vector3d(0, 0.5, 0);
    CHECK((mesh.colors[i] - expected).norm() < 1e-6);
  }
}

TEST_CASE("LoadMesh rejects a model with two different diffuse textures", "[mesh_io]") {
  TemporaryDirectory dir;
  WriteImageAtomically(dir / "a.png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)));
  WriteImageAtomically(dir / "b.png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(4, 5, 6)));
  WriteText(dir / "two.mtl", "newmtl a\nmap_Kd a.png\nnewmtl b\nmap_Kd b.png\n");
  WriteText(dir / "two.obj",
            "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
            "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 2/2 4/3\n");
  RequireInputErrorNaming(dir / "two.obj", dir / "two.obj");
}

TEST_CASE("LoadMesh decodes a glTF texture embedded as a data URI", "[mesh_io]") {
  if (!Assimp::Importer().IsExtensionSupported(".gltf")) {
    WARN("assimp was built without the glTF importer; skipping");
    return;
  }
  TemporaryDirectory dir;
  cv::Mat texture(3, 5, CV_8UC3);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 5; ++col) texture.at<cv::Vec3b>(row, col) = cv::Vec3b(30 * col, 80 * row, 7);
  }
  std::vector<uchar> png;
  REQUIRE(cv::imencode(".png", texture, png));
  std::string buffer;
  for (float value : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) Append<float>(buffer, value, false);
  for (float value : {0.f, 0.f, 1.f, 0.f, 0.f, 1.f}) Append<float>(buffer, value, false);
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
    "textures": [{"source": 0}],
    "images": [{"uri": "data:image/png;base64,)" + Base64(std::string(png.begin(), png.end())) + R"("}],
    "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" + Base64(buffer) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}]
  })";
  WriteText(dir / "textured.gltf", gltf);
  const Mesh mesh = LoadMesh(dir / "textured.gltf", {1.0, "y"});
  REQUIRE(mesh.texture.size() == texture.size());
  CHECK(cv::norm(mesh.texture, texture, cv::NORM_INF) == 0.0);
  REQUIRE(mesh.uvs.size() == 3);
  // glTF puts v = 0 at the top row, the mesh convention at the bottom row: file (u, v) is
  // loaded as (u, 1 - v).
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> expected = {
      {{0, 0, 0}, {0, 1}}, {{1, 0, 0}, {1, 1}}, {{0, 0, 1}, {0, 0}}};
  int matched = 0;
  for (size_t i = 0; i < 3; ++i) {
    for (const auto& [position, uv] : expected) {
      if ((mesh.vertices[i] - position).norm() < 1e-12) {
        ++matched;
        CHECK((mesh.uvs[i] - uv).norm() < 1e-7);
      }
    }
  }
  CHECK(matched == 3);
}

TEST_CASE("LoadMesh turns bad files into one-line InputErrors naming the file", "[mesh_io]") {
  TemporaryDirectory dir;
  const PlyFixture fixture;
  SECTION("missing files") {
    RequireInputErrorNaming(dir / "missing.ply", dir / "missing.ply");
    RequireInputErrorNaming(dir / "missing.obj", dir / "missing.obj");
    RequireInputErrorNaming(dir.path(), dir.path());
  }
  SECTION("empty files") {
    WriteText(dir / "empty.ply", "");
    WriteText(dir / "empty.obj", "");
    WriteText(dir / "empty.stl", "");
    RequireInputErrorNaming(dir / "empty.ply", dir / "empty.ply");
    RequireInputErrorNaming(dir / "empty.obj", dir / "empty.obj");
    RequireInputErrorNaming(dir / "empty.stl", dir / "empty.stl");
  }
  SECTION("not a mesh") {
    WriteText(dir / "text.obj", "this is not a mesh\n");
    WriteText(dir / "text.ply", "this is not a mesh\n");
    WriteText(dir / "text.xyz123", "this is not a mesh\n");
    RequireInputErrorNaming(dir / "text.obj", dir / "text.obj");
    RequireInputErrorNaming(dir / "text.ply", dir / "text.ply");
    RequireInputErrorNaming(dir / "text.xyz123", dir / "text.xyz123");
  }
  SECTION("an OBJ group whose face names a vertex that does not exist") {
    // corpus/mesh/leak_face_index_out_of_range.obj: assimp leaks the group's mesh when it throws
    // here (tests/sanitizer/lsan.supp); rrbench must still answer with an InputError.
    WriteText(dir / "index.obj", "o tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng part2\nf 2 3 4\n");
    RequireInputErrorNaming(dir / "index.obj", dir / "index.obj");
  }
  SECTION("truncated binary PLY") {
    const std::string bytes = BinaryPly(fixture, false);
    for (size_t cut : {size_t(1), size_t(5), size_t(60), bytes.size() - 250}) {
      WriteText(dir / "truncated.ply", bytes.substr(0, bytes.size() - cut));
      RequireInputErrorNaming(dir / "truncated.ply", dir / "truncated.ply");
    }
  }
  SECTION("binary PLY header claiming far more vertices than the file holds") {
    std::string bytes = BinaryPly(fixture, false);
    bytes.replace(bytes.find("element vertex 5"), 16, "element vertex 4000000000");
    WriteText(dir / "huge.ply", bytes);
    RequireInputErrorNaming(dir / "huge.ply", dir / "huge.ply");
  }
  SECTION("element without properties and an enormous count") {
    std::string text = AsciiPly(fixture);
    text.replace(text.find("end_header"), 10, "element nothing 18446744073709551615\nend_header");
    WriteText(dir / "empty_element.ply", text);
    RequireFixtureMesh(LoadMesh(dir / "empty_element.ply"), fixture, 1e-12);
    text.replace(text.find("18446744073709551615"), 20, "18446744073709551616");
    WriteText(dir / "overflow.ply", text);
    RequireInputErrorNaming(dir / "overflow.ply", dir / "overflow.ply");
  }
  SECTION("truncated ASCII PLY and malformed headers") {
    const std::string text = AsciiPly(fixture);
    WriteText(dir / "short.ply", text.substr(0, text.size() - 8));
    RequireInputErrorNaming(dir / "short.ply", dir / "short.ply");
    WriteText(dir / "noend.ply", text.substr(0, text.find("end_header")));
    RequireInputErrorNaming(dir / "noend.ply", dir / "noend.ply");
    std::string bad_format = text;
    bad_format.replace(bad_format.find("ascii"), 5, "binary_middle_endian");
    WriteText(dir / "format.ply", bad_format);
    RequireInputErrorNaming(dir / "format.ply", dir / "format.ply");
    std::string bad_type = text;
    bad_type.replace(bad_type.find("float x"), 7, "quad x");
    WriteText(dir / "type.ply", bad_type);
    RequireInputErrorNaming(dir / "type.ply", dir / "type.ply");
    std::string bad_number = text;
    bad_number.replace(bad_number.find("end_header\n") + 11, 3, "0.5x");
    WriteText(dir / "number.ply", bad_number);
    RequireInputErrorNaming(dir / "number.ply", dir / "number.ply");
  }
  SECTION("PLY without faces") {
    const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\n";
    WriteText(dir / "points.ply", header + "end_header\n0 0 0\n1 0 0\n0 1 0\n");
    RequireInputErrorNaming(dir / "points.ply", dir / "points.ply");
    WriteText(dir / "zero_faces.ply", header + "element face 0\nproperty list uchar int "
                                               "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
    RequireInputErrorNaming(dir / "zero_faces.ply", dir / "zero_faces.ply");
  }
  SECTION("PLY faces out of range or too short") {
    const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\n"
                               "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
    WriteText(dir / "range.ply", header + "3 0 1 3\n");
    RequireInputErrorNaming(dir / "range.ply", dir / "range.ply");
    WriteText(dir / "negative.ply", header + "3 0 -1 2\n");
    RequireInputErrorNaming(dir / "negative.ply", dir / "negative.ply");
    WriteText(dir / "line.ply", header + "2 0 1\n");
    RequireInputErrorNaming(dir / "line.ply", dir / "line.ply");
  }
  SECTION("NaN vertex") {
    std::string text = AsciiPly(fixture);
    text.replace(text.find("end_header\n") + 11, 3, "nan");
    WriteText(dir / "nan.ply", text);
    RequireInputErrorNaming(dir / "nan.ply", dir / "nan.ply");
    WriteText(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n");
    RequireInputErrorNaming(dir / "nan.obj", dir / "nan.obj");
  }
  SECTION("unreadable texture") {
    std::string text = AsciiPly(fixture);
    text.replace(text.find("comment made by a test"), 22, "comment TextureFile missing.png");
    WriteText(dir / "textured.ply", text);
    RequireInputErrorNaming(dir / "textured.ply", dir / "missing.png");
    RequireInputErrorNaming(dir / "textured.ply", dir / "textured.ply");
    WriteText(dir / "missing.png", "not a png");
    RequireInputErrorNaming(dir / "textured.ply", dir / "missing.png");

    WriteTexturedCubeObj(dir, cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)));
    std::filesystem::remove(dir / "textures" / "cube.png");
    RequireInputErrorNaming(dir / "cube.obj", dir / "textures" / "cube.png");
    RequireInputErrorNaming(dir / "cube.obj", dir / "cube.obj");
  }
}

// Issue 16 (docs/fuzzing.md, the mesh fuzz target's inputs): a NaN normal or colour in an OBJ (or
// PLY) was kept, and only vertices were checked for finite values.
TEST_CASE("LoadMesh refuses non-finite normals, colours and texture coordinates", "[mesh_io]") {
  TemporaryDirectory dir;
  WriteText(dir / "normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n");
  WriteText(dir / "colour.obj", "v 0 0 0 nan 0 0\nv 1 0 0 1 0 0\nv 0 1 0 1 0 0\nf 1 2 3\n");
  WriteText(dir / "uv.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "property float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0 0 inf\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n");
  CHECK_THROWS_WITH(LoadMesh(dir / "normal.obj"), Catch::Contains("normal.obj") && Catch::Contains("normal 0") &&
                                                      Catch::Contains("finite"));
  CHECK_THROWS_WITH(LoadMesh(dir / "colour.obj"), Catch::Contains("colour.obj") && Catch::Contains("color 0") &&
                                                      Catch::Contains("finite"));
  CHECK_THROWS_WITH(LoadMesh(dir / "uv.ply"), Catch::Contains("uv.ply") && Catch::Contains("uv 0") && Catch::Contains("finite"));
}

TEST_CASE("LoadMesh gives a valid mesh or an InputError for corrupted PLY files, never a crash",
          "[mesh_io]") {
  TemporaryDirectory dir;
  const PlyFixture fixture;
  Rng rng(13);
  int rejected = 0;
  for (const std::string& original :
       {AsciiPly(fixture), BinaryPly(fixture, false), BinaryPly(fixture, true)}) {
    for (int trial = 0; trial < 150; ++trial) {
      std::string bytes = original;
      const int flips = static_cast<int>(rng.UniformInt(1, 4));
      for (int k = 0; k < flips; ++k) {
        const size_t at = static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(bytes.size()) - 1));
        bytes[at] = static_cast<char>(rng.UniformInt(0, 255));
      }
      if (trial % 3 == 0) bytes.resize(static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(bytes.size()))));
      const std::filesystem::path path = dir / ("corrupt_" + std::to_string(trial) + ".ply");
      WriteText(path, bytes);
      try {
        const Mesh mesh = LoadMesh(path);
        CHECK_NOTHROW(mesh.Check("loaded"));
        CHECK(mesh.normals.size() == mesh.vertices.size());
      } catch (const InputError& error) {
        ++rejected;
        INFO(error.what());
        CHECK(NamesFile(error.what(), path));
      }
    }
  }
  CHECK(rejected > 100);  // most corruptions are caught, not read as a different mesh
}

TEST_CASE("MeshLoadOptions::Check rejects bad scales and unknown up axes", "[mesh_io]") {
  CHECK_NOTHROW(MeshLoadOptions{}.Check());
  CHECK_NOTHROW(MeshLoadOptions{0.001, "y"}.Check());
  for (double scale : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
    CHECK_THROWS_AS((MeshLoadOptions{scale, "z"}.Check()), InputError);
  }
  for (const char* axis : {"", "Y", "w", "+w", "--z", "z+"}) {
    CHECK_THROWS_AS((MeshLoadOptions{1.0, axis}.Check()), InputError);
  }
  // Signed axes (issue 15): every one is a proper rotation taking its axis to +z.
  for (const char* axis : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
    const MeshLoadOptions options{1.0, axis};
    CHECK_NOTHROW(options.Check());
    const Eigen::Matrix3d rotation = options.ObjFromFile();
    CHECK((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(rotation.determinant() == Approx(1.0));
    Eigen::Vector3d up = Eigen::Vector3d::Zero();
    up[axis[1] - 'x'] = axis[0] == '+' ? 1.0 : -1.0;
    CHECK((rotation * up - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  }
  TemporaryDirectory dir;
  WriteText(dir / "model.ply", AsciiPly(PlyFixture()));
  CHECK_THROWS_AS(LoadMesh(dir / "model.ply", {1.0, "up"}), InputError);
}

}  // namespace
}  // namespace rrbench
