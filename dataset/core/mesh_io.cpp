#include "dataset/core/mesh_io.h"

#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cctype>
#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/ply_reader.h"
#include "dataset/core/texture_image.h"

namespace rrbench {
namespace {

std::string LowerCase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// obj_from_file: turns the file's up axis into +z with a proper rotation ("x" is "+x", ...).
Eigen::Matrix3d ObjFromFileRotation(const std::string& up_axis) {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  if (up_axis == "y" || up_axis == "+y") {
    // +90 degrees about x: (x, y, z) -> (x, -z, y).
    rotation << 1, 0, 0,
                0, 0, -1,
                0, 1, 0;
  } else if (up_axis == "-y") {
    // -90 degrees about x: (x, y, z) -> (x, z, -y).
    rotation << 1, 0, 0,
                0, 0, 1,
                0, -1, 0;
  } else if (up_axis == "x" || up_axis == "+x") {
    // -90 degrees about y: (x, y, z) -> (-z, y, x).
    rotation << 0, 0, -1,
                0, 1, 0,
                1, 0, 0;
  } else if (up_axis == "-x") {
    // +90 degrees about y: (x, y, z) -> (z, y, -x).
    rotation << 0, 0, 1,
                0, 1, 0,
                -1, 0, 0;
  } else if (up_axis == "-z") {
    // 180 degrees about x: (x, y, z) -> (x, -y, -z).
    rotation << 1, 0, 0,
                0, -1, 0,
                0, 0, -1;
  }
  return rotation;
}

// An image stored inside the model file (GLB, glTF data URI): compressed bytes or raw BGRA texels.
cv::Mat DecodeEmbeddedTexture(const aiTexture& embedded, const std::string& name,
                              const std::string& file) {
  cv::Mat texture;
  try {
    if (embedded.mHeight == 0) {
      const cv::Mat bytes(1, static_cast<int>(embedded.mWidth), CV_8UC1, embedded.pcData);
      texture = cv::imdecode(bytes, cv::IMREAD_COLOR);
    } else {
      const cv::Mat bgra(static_cast<int>(embedded.mHeight), static_cast<int>(embedded.mWidth),
                         CV_8UC4, embedded.pcData);
      cv::cvtColor(bgra, texture, cv::COLOR_BGRA2BGR);
    }
  } catch (const cv::Exception&) {
    texture.release();
  }
  if (texture.empty()) {
    throw InputError(file, "texture " + name, "expected a decodable embedded image");
  }
  return texture;
}

Mesh ReadWithAssimp(const std::filesystem::path& path) {
  const std::string file = path.string();
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // A Collada file is read in its own coordinates, like every other format (assimp would turn a
  // Z_UP file y-up); its <unit> is still applied, so a Collada file comes in metres.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(file, "",
                     std::string("expected a mesh file assimp can read (") +
                         importer.GetErrorString() + ")");
  }

  std::vector<const aiMesh*> meshes;
  for (unsigned int i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[i];
    if (mesh != nullptr && (mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0) {
      meshes.push_back(mesh);
    }
  }
  const bool all_have_normals =
      !meshes.empty() && std::all_of(meshes.begin(), meshes.end(),
                                     [](const aiMesh* mesh) { return mesh->HasNormals(); });
  const bool any_has_colors = std::any_of(meshes.begin(), meshes.end(), [](const aiMesh* mesh) {
    return mesh->HasVertexColors(0);
  });
  const bool any_has_uvs = std::any_of(meshes.begin(), meshes.end(), [](const aiMesh* mesh) {
    return mesh->HasTextureCoords(0);
  });

  // Each part's material: its diffuse colour and whether it names a texture.
  std::vector<aiColor4D> diffuse_of(meshes.size(), aiColor4D(1.0f, 1.0f, 1.0f, 1.0f));
  bool any_texture = false;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const aiMaterial* material = meshes[i]->mMaterialIndex < scene->mNumMaterials
                                     ? scene->mMaterials[meshes[i]->mMaterialIndex]
                                     : nullptr;
    if (material == nullptr) continue;
    material->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse_of[i]);
    aiString texture;
    any_texture = any_texture || (material->GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS &&
                                  texture.length > 0);
  }
  // Parts painted by materials of different colours (a robot's white shells and black joints)
  // keep them as vertex colours when nothing else colours the file.
  bool materials_differ = false;
  for (const aiColor4D& diffuse : diffuse_of) {
    materials_differ = materials_differ || diffuse.r != diffuse_of.front().r ||
                       diffuse.g != diffuse_of.front().g || diffuse.b != diffuse_of.front().b;
  }
  const bool colour_vertices = any_has_colors || (materials_differ && !any_texture);

  Mesh result;
  std::string texture_name;
  for (size_t part = 0; part < meshes.size(); ++part) {
    const aiMesh* mesh = meshes[part];
    const int offset = static_cast<int>(result.vertices.size());
    const aiMaterial* material =
        mesh->mMaterialIndex < scene->mNumMaterials ? scene->mMaterials[mesh->mMaterialIndex]
                                                    : nullptr;
    const aiColor4D diffuse = diffuse_of[part];
    if (material != nullptr) {
      aiString texture;
      if (material->GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS &&
          texture.length > 0) {
        const std::string name = texture.C_Str();
        if (!texture_name.empty() && name != texture_name) {
          throw InputError(file, "textures",
                           "expected at most one diffuse texture image, found '" + texture_name +
                               "' and '" + name + "'");
        }
        texture_name = name;
      }
    }
    for (unsigned int v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& position = mesh->mVertices[v];
      result.vertices.emplace_back(position.x, position.y, position.z);
      if (all_have_normals) {
        const aiVector3D& normal = mesh->mNormals[v];
        result.normals.emplace_back(normal.x, normal.y, normal.z);
      }
      if (colour_vertices) {
        // A part without vertex colours takes its material's diffuse colour.
        const aiColor4D color = mesh->HasVertexColors(0) ? mesh->mColors[0][v] : diffuse;
        result.colors.emplace_back(color.r, color.g, color.b);
      }
      if (any_has_uvs) {
        const aiVector3D uv =
            mesh->HasTextureCoords(0) ? mesh->mTextureCoords[0][v] : aiVector3D(0.0f, 0.0f, 0.0f);
        result.uvs.emplace_back(uv.x, uv.y);
      }
    }
    for (unsigned int f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      result.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                    offset + static_cast<int>(face.mIndices[1]),
                                    offset + static_cast<int>(face.mIndices[2]));
    }
  }

  if (!texture_name.empty()) {
    if (const aiTexture* embedded = scene->GetEmbeddedTexture(texture_name.c_str())) {
      result.texture = DecodeEmbeddedTexture(*embedded, texture_name, file);
    } else {
      std::string relative = texture_name;
      std::replace(relative.begin(), relative.end(), '\\', '/');  // Windows-made OBJ/MTL files
      result.texture = ReadTextureImage(path.parent_path() / relative, file);
    }
  }
  return result;
}

}  // namespace

bool IsUpAxisName(const std::string& up_axis) {
  for (const char* name : {"x", "y", "z", "+x", "-x", "+y", "-y", "+z", "-z"}) {
    if (up_axis == name) return true;
  }
  return false;
}

Eigen::Matrix3d MeshLoadOptions::ObjFromFile() const { return ObjFromFileRotation(up_axis); }

void MeshLoadOptions::Check() const {
  if (!std::isfinite(scale_to_metres) || scale_to_metres <= 0.0) {
    throw InputError("", "scale_to_metres",
                     "expected a finite positive number, got " + std::to_string(scale_to_metres));
  }
  if (!IsUpAxisName(up_axis)) {
    throw InputError("", "up_axis", "expected +x, -x, +y, -y, +z or -z, got \"" + up_axis + "\"");
  }
}

Mesh LoadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  options.Check();
  const std::string file = path.string();
  Mesh mesh;
  try {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) {
      throw InputError(file, "", "expected an existing mesh file");
    }
    mesh = LowerCase(path.extension().string()) == ".ply" ? ReadPly(path) : ReadWithAssimp(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& exception) {
    throw InputError(file, "", std::string("expected a readable mesh file (") + exception.what() + ")");
  }

  const Eigen::Matrix3d rotation = options.ObjFromFile();
  for (Eigen::Vector3d& vertex : mesh.vertices) vertex = rotation * (options.scale_to_metres * vertex);
  for (Eigen::Vector3d& normal : mesh.normals) normal = rotation * normal;
  mesh.Check(file);
  if (mesh.normals.empty()) ComputeVertexNormals(mesh);
  return mesh;
}

namespace {

void AppendLittleEndian32(std::string& bytes, uint32_t word) {
  for (int shift = 0; shift < 32; shift += 8) bytes.push_back(static_cast<char>((word >> shift) & 0xFF));
}

void AppendFloat(std::string& bytes, double value) {
  const float single = static_cast<float>(value);
  uint32_t word;
  std::memcpy(&word, &single, sizeof(word));
  AppendLittleEndian32(bytes, word);
}

unsigned char ColorByte(double channel) {
  return static_cast<unsigned char>(std::lround(std::clamp(channel, 0.0, 1.0) * 255.0));
}

}  // namespace

void WritePly(const Mesh& mesh, const std::filesystem::path& path, const std::string& texture_file) {
  const std::string file = path.string();
  mesh.Check(file);
  if (texture_file.find_first_of("\r\n") != std::string::npos) {
    throw InputError(file, "texture_file", "expected a file name without line breaks");
  }
  std::vector<Eigen::Vector3d> computed_normals;
  const std::vector<Eigen::Vector3d>* normals = &mesh.normals;
  if (mesh.normals.empty()) {
    Mesh copy;
    copy.vertices = mesh.vertices;
    copy.triangles = mesh.triangles;
    ComputeVertexNormals(copy);
    computed_normals = std::move(copy.normals);
    normals = &computed_normals;
  }
  const bool has_colors = !mesh.colors.empty();
  const bool has_uvs = !mesh.uvs.empty();

  std::string bytes = "ply\nformat binary_little_endian 1.0\n";
  if (!texture_file.empty()) bytes += "comment TextureFile " + texture_file + "\n";
  bytes += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  bytes += "property float x\nproperty float y\nproperty float z\n";
  bytes += "property float nx\nproperty float ny\nproperty float nz\n";
  if (has_colors) bytes += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (has_uvs) bytes += "property float texture_u\nproperty float texture_v\n";
  bytes += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  bytes += "property list uchar int vertex_indices\nend_header\n";

  const size_t vertex_bytes = 24 + (has_colors ? 3 : 0) + (has_uvs ? 8 : 0);
  bytes.reserve(bytes.size() + mesh.vertices.size() * vertex_bytes + mesh.triangles.size() * 13);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) AppendFloat(bytes, mesh.vertices[i][k] * 1000.0);  // millimetres
    for (int k = 0; k < 3; ++k) AppendFloat(bytes, (*normals)[i][k]);
    if (has_colors) {
      for (int k = 0; k < 3; ++k) bytes.push_back(static_cast<char>(ColorByte(mesh.colors[i][k])));
    }
    if (has_uvs) {
      AppendFloat(bytes, mesh.uvs[i].x());
      AppendFloat(bytes, mesh.uvs[i].y());
    }
  }
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    bytes.push_back(static_cast<char>(3));
    for (int k = 0; k < 3; ++k) AppendLittleEndian32(bytes, static_cast<uint32_t>(triangle[k]));
  }
  WriteFileAtomically(path, bytes);
}

}  // namespace rrbench
