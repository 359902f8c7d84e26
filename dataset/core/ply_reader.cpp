#include "dataset/core/ply_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/texture_image.h"

namespace rrbench {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> ParseType(const std::string& name) {
  if (name == "char" || name == "int8") return PlyType::kInt8;
  if (name == "uchar" || name == "uint8") return PlyType::kUint8;
  if (name == "short" || name == "int16") return PlyType::kInt16;
  if (name == "ushort" || name == "uint16") return PlyType::kUint16;
  if (name == "int" || name == "int32") return PlyType::kInt32;
  if (name == "uint" || name == "uint32") return PlyType::kUint32;
  if (name == "float" || name == "float32") return PlyType::kFloat32;
  if (name == "double" || name == "float64") return PlyType::kFloat64;
  return std::nullopt;
}

size_t TypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool IsFloatType(PlyType type) { return type == PlyType::kFloat32 || type == PlyType::kFloat64; }

// Integer colour channels span [0, type max]; float channels are already in [0, 1].
double ColorScale(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
      return 1.0 / 127.0;
    case PlyType::kUint8:
      return 1.0 / 255.0;
    case PlyType::kInt16:
      return 1.0 / 32767.0;
    case PlyType::kUint16:
      return 1.0 / 65535.0;
    case PlyType::kInt32:
      return 1.0 / 2147483647.0;
    case PlyType::kUint32:
      return 1.0 / 4294967295.0;
    default:
      return 1.0;
  }
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the value type (of the entries, for a list)
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::string texture_file;
  size_t body_offset = 0;
};

std::vector<std::string> SplitWords(const std::string& line) {
  std::istringstream stream(line);
  std::vector<std::string> words;
  std::string word;
  while (stream >> word) words.push_back(word);
  return words;
}

PlyHeader ParseHeader(const std::string& content, const std::string& file) {
  PlyHeader header;
  size_t position = 0;
  int line_number = 0;
  bool has_format = false;
  while (true) {
    const size_t end = content.find('\n', position);
    if (end == std::string::npos) {
      throw InputError(file, "header",
                       line_number == 0 ? "expected a PLY file (first line 'ply')"
                                        : "expected a PLY header ending in 'end_header'");
    }
    std::string line = content.substr(position, end - position);
    position = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    ++line_number;
    const std::string where = "header line " + std::to_string(line_number);
    if (line_number == 1) {
      if (line != "ply") throw InputError(file, "header", "expected a PLY file (first line 'ply')");
      continue;
    }
    const std::vector<std::string> words = SplitWords(line);
    if (words.empty()) continue;
    const std::string& keyword = words[0];
    if (keyword == "end_header") break;
    if (keyword == "comment") {
      if (words.size() >= 2 && words[1] == "TextureFile") {
        const size_t name_start = line.find("TextureFile") + std::strlen("TextureFile");
        const size_t first = line.find_first_not_of(" \t", name_start);
        const size_t last = line.find_last_not_of(" \t");
        if (first != std::string::npos) header.texture_file = line.substr(first, last - first + 1);
      }
    } else if (keyword == "obj_info") {
      // Free text, nothing to read.
    } else if (keyword == "format") {
      if (words.size() < 2) throw InputError(file, where, "expected 'format TYPE VERSION'");
      if (words[1] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        throw InputError(file, where,
                         "expected format ascii, binary_little_endian or binary_big_endian, got '" +
                             words[1] + "'");
      }
      has_format = true;
    } else if (keyword == "element") {
      uint64_t count = 0;
      const char* count_end = words.size() == 3 ? words[2].data() + words[2].size() : nullptr;
      const std::from_chars_result parsed =
          count_end == nullptr ? std::from_chars_result{nullptr, std::errc::invalid_argument}
                               : std::from_chars(words[2].data(), count_end, count);
      if (parsed.ec != std::errc() || parsed.ptr != count_end) {
        throw InputError(file, where, "expected 'element NAME COUNT' with a non-negative COUNT");
      }
      header.elements.push_back({words[1], count, {}});
    } else if (keyword == "property") {
      if (header.elements.empty()) {
        throw InputError(file, where, "expected an 'element' line before the first 'property'");
      }
      PlyProperty property;
      if (words.size() == 5 && words[1] == "list") {
        const std::optional<PlyType> count_type = ParseType(words[2]);
        const std::optional<PlyType> value_type = ParseType(words[3]);
        if (!count_type || !value_type || IsFloatType(*count_type)) {
          throw InputError(file, where,
                           "expected 'property list COUNT_TYPE VALUE_TYPE NAME' with an integer "
                           "COUNT_TYPE");
        }
        property = {words[4], *value_type, true, *count_type};
      } else if (words.size() == 3) {
        const std::optional<PlyType> type = ParseType(words[1]);
        if (!type) throw InputError(file, where, "expected a PLY type, got '" + words[1] + "'");
        property.name = words[2];
        property.type = *type;
      } else {
        throw InputError(file, where, "expected 'property TYPE NAME' or 'property list ...'");
      }
      header.elements.back().properties.push_back(property);
    } else {
      throw InputError(file, where, "expected a PLY header line, got '" + line + "'");
    }
  }
  if (!has_format) throw InputError(file, "header", "expected a 'format' line");
  header.body_offset = position;
  return header;
}

/// Reads values in the body's order. The record being read (element name and index) is kept
/// for error messages, whose text is only built when one is thrown.
class BodyReader {
 public:
  BodyReader(const std::string& content, size_t offset, PlyFormat format, const std::string& file)
      : data_(content.data()),
        position_(offset),
        size_(content.size()),
        format_(format),
        file_(file) {}

  void SetRecord(const std::string& element, uint64_t record) {
    element_ = &element;
    record_ = record;
  }

  std::string Context() const { return *element_ + " " + std::to_string(record_); }

  double Read(PlyType type) {
    return format_ == PlyFormat::kAscii ? ReadAscii() : ReadBinary(type);
  }

  size_t Remaining() const { return size_ - position_; }

 private:
  double ReadAscii() {
    while (position_ < size_ && std::isspace(static_cast<unsigned char>(data_[position_]))) {
      ++position_;
    }
    if (position_ >= size_) Truncated();
    size_t token_end = position_;
    while (token_end < size_ && !std::isspace(static_cast<unsigned char>(data_[token_end]))) {
      ++token_end;
    }
    const char* begin = data_ + position_;
    const char* end = data_ + token_end;
    if (*begin == '+') ++begin;  // from_chars does not take a leading '+'
    double value = 0.0;
    const std::from_chars_result result = std::from_chars(begin, end, value);
    if (result.ec != std::errc() || result.ptr != end) {
      throw InputError(file_, Context(),
                       "expected a number, got '" + std::string(data_ + position_, end) + "'");
    }
    position_ = token_end;
    return value;
  }

  double ReadBinary(PlyType type) {
    const size_t size = TypeSize(type);
    if (size > size_ - position_) Truncated();
    unsigned char bytes[8];
    std::memcpy(bytes, data_ + position_, size);
    position_ += size;
    const bool file_little_endian = format_ == PlyFormat::kBinaryLittleEndian;
    const uint16_t probe = 1;
    const bool host_little_endian = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    if (file_little_endian != host_little_endian) {
      for (size_t i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
    }
    switch (type) {
      case PlyType::kInt8: return Decode<int8_t>(bytes);
      case PlyType::kUint8: return Decode<uint8_t>(bytes);
      case PlyType::kInt16: return Decode<int16_t>(bytes);
      case PlyType::kUint16: return Decode<uint16_t>(bytes);
      case PlyType::kInt32: return Decode<int32_t>(bytes);
      case PlyType::kUint32: return Decode<uint32_t>(bytes);
      case PlyType::kFloat32: return Decode<float>(bytes);
      case PlyType::kFloat64: return Decode<double>(bytes);
    }
    return 0.0;
  }

  template <typename T>
  static double Decode(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }

  [[noreturn]] void Truncated() const {
    throw InputError(file_, Context(), "expected more data, the file ends early (truncated?)");
  }

  const char* data_;
  size_t position_;
  size_t size_;
  PlyFormat format_;
  const std::string& file_;
  const std::string* element_ = nullptr;
  uint64_t record_ = 0;
};

std::string FormatNumber(double value) {
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  std::ostringstream stream;
  stream << value;
  return stream.str();
}

int FindProperty(const PlyElement& element, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (size_t i = 0; i < element.properties.size(); ++i) {
      if (!element.properties[i].is_list && element.properties[i].name == name) {
        return static_cast<int>(i);
      }
    }
  }
  return -1;
}

// Indices of a group of scalar properties that must all be present (first matching name set).
std::optional<std::vector<int>> FindGroup(
    const PlyElement& element, std::initializer_list<std::initializer_list<const char*>> sets) {
  for (const auto& names : sets) {
    std::vector<int> indices;
    for (const char* name : names) {
      const int index = FindProperty(element, {name});
      if (index < 0) break;
      indices.push_back(index);
    }
    if (indices.size() == names.size()) return indices;
  }
  return std::nullopt;
}

/// How the records of one element are read: which properties hold what, and how many records
/// to reserve room for.
struct ElementLayout {
  bool is_vertex = false, is_face = false;
  std::optional<std::vector<int>> position, normal, color, uv;  ///< vertex property indices
  int index_list = -1;  ///< face: the vertex index list property
  size_t reserve = 0;
};

/// The layout of `element`, checking what the element must have; reserves room in `mesh`.
/// `has_vertices` says whether a vertex element came before (a second one is an error).
ElementLayout PlanElement(const PlyElement& element, const PlyHeader& header, const BodyReader& reader,
                          const std::string& file, bool* has_vertices, Mesh& mesh) {
  ElementLayout layout;
  // The smallest a record can be (an ASCII value takes a character and a separator) bounds the
  // count the rest of the file can hold, so a corrupt count cannot exhaust memory.
  size_t record_bytes = 0;
  for (const PlyProperty& property : element.properties) {
    const PlyType first_type = property.is_list ? property.count_type : property.type;
    record_bytes += header.format == PlyFormat::kAscii ? 2 : TypeSize(first_type);
  }
  const uint64_t max_records =
      record_bytes == 0 ? element.count : (reader.Remaining() + 1) / record_bytes;
  if (header.format != PlyFormat::kAscii && element.count > max_records) {
    throw InputError(file, "element " + element.name,
                     "expected " + std::to_string(element.count) +
                         " records, the file ends early (truncated?)");
  }
  layout.reserve = static_cast<size_t>(std::min(element.count, max_records));
  layout.is_vertex = element.name == "vertex";
  layout.is_face = element.name == "face";
  if (layout.is_vertex) {
    if (*has_vertices) throw InputError(file, "element vertex", "expected one vertex element");
    *has_vertices = true;
    layout.position = FindGroup(element, {{"x", "y", "z"}});
    if (!layout.position) throw InputError(file, "element vertex", "expected properties x, y and z");
    layout.normal = FindGroup(element, {{"nx", "ny", "nz"}});
    layout.color = FindGroup(element, {{"red", "green", "blue"}, {"diffuse_red", "diffuse_green", "diffuse_blue"}});
    layout.uv = FindGroup(element, {{"texture_u", "texture_v"}, {"s", "t"}, {"u", "v"}});
    mesh.vertices.reserve(layout.reserve);
    if (layout.normal) mesh.normals.reserve(layout.reserve);
    if (layout.color) mesh.colors.reserve(layout.reserve);
    if (layout.uv) mesh.uvs.reserve(layout.reserve);
  }
  if (layout.is_face) {
    for (size_t i = 0; i < element.properties.size(); ++i) {
      const PlyProperty& property = element.properties[i];
      if (property.is_list &&
          (property.name == "vertex_indices" || property.name == "vertex_index")) {
        layout.index_list = static_cast<int>(i);
        break;
      }
    }
    if (layout.index_list < 0) {
      throw InputError(file, "element face", "expected a list property vertex_indices");
    }
    if (IsFloatType(element.properties[layout.index_list].type)) {
      throw InputError(file, "element face", "expected integer vertex indices");
    }
    mesh.triangles.reserve(layout.reserve);
  }
  return layout;
}

/// Reads the records of `element` into `mesh`: vertices with their normals, colours and
/// texture coordinates, faces fanned into triangles (indices checked against vertex_count).
void ReadRecords(const PlyElement& element, const ElementLayout& layout, uint64_t vertex_count,
                 const std::string& file, BodyReader& reader, Mesh& mesh) {
  std::vector<double> scalars(element.properties.size(), 0.0);
  std::vector<int> polygon;
  for (uint64_t record = 0; record < element.count; ++record) {
    reader.SetRecord(element.name, record);
    for (size_t p = 0; p < element.properties.size(); ++p) {
      const PlyProperty& property = element.properties[p];
      if (!property.is_list) {
        scalars[p] = reader.Read(property.type);
        continue;
      }
      const double count = reader.Read(property.count_type);
      if (!(count >= 0.0) || count != std::floor(count)) {
        throw InputError(file, reader.Context() + " " + property.name,
                         "expected a non-negative integer list length");
      }
      const bool keep = static_cast<int>(p) == layout.index_list;
      if (keep) polygon.clear();
      for (uint64_t k = 0; k < static_cast<uint64_t>(count); ++k) {
        const double value = reader.Read(property.type);
        if (!keep) continue;
        if (!(value >= 0.0 && value < static_cast<double>(vertex_count)) ||
            value != std::floor(value)) {
          throw InputError(file, reader.Context(),
                           "expected vertex indices in [0, " + std::to_string(vertex_count) +
                               "), got " + FormatNumber(value));
        }
        polygon.push_back(static_cast<int>(value));
      }
      if (keep) {
        if (polygon.size() < 3) {
          throw InputError(file, reader.Context(),
                           "expected at least 3 vertex indices, got " +
                               std::to_string(polygon.size()));
        }
        for (size_t k = 1; k + 1 < polygon.size(); ++k) {
          mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
        }
      }
    }
    if (layout.is_vertex) {
      const std::vector<int>& xyz = *layout.position;
      mesh.vertices.emplace_back(scalars[xyz[0]], scalars[xyz[1]], scalars[xyz[2]]);
      if (layout.normal) {
        mesh.normals.emplace_back(scalars[(*layout.normal)[0]], scalars[(*layout.normal)[1]],
                                  scalars[(*layout.normal)[2]]);
      }
      if (layout.color) {
        Eigen::Vector3d rgb;
        for (int c = 0; c < 3; ++c) {
          const int index = (*layout.color)[c];
          rgb[c] = scalars[index] * ColorScale(element.properties[index].type);
        }
        mesh.colors.push_back(rgb);
      }
      if (layout.uv) mesh.uvs.emplace_back(scalars[(*layout.uv)[0]], scalars[(*layout.uv)[1]]);
    }
  }
}

}  // namespace

Mesh ReadPly(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string content = ReadFileToString(path);
  const PlyHeader header = ParseHeader(content, file);
  BodyReader reader(content, header.body_offset, header.format, file);

  uint64_t vertex_count = 0;
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex") vertex_count = element.count;
  }
  if (vertex_count > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
    throw InputError(file, "element vertex",
                     "expected at most " + std::to_string(std::numeric_limits<int>::max()) +
                         " vertices");
  }

  Mesh mesh;
  bool has_vertices = false;
  for (const PlyElement& element : header.elements) {
    const ElementLayout layout = PlanElement(element, header, reader, file, &has_vertices, mesh);
    if (element.properties.empty()) continue;  // records without data, whatever their count
    ReadRecords(element, layout, vertex_count, file, reader, mesh);
  }

  if (!header.texture_file.empty()) {
    mesh.texture = ReadTextureImage(path.parent_path() / header.texture_file, file);
  }
  return mesh;
}

}  // namespace rrbench
