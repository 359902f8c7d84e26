#include "dataset/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "dataset/core/input_error.h"

namespace rrbench {

std::filesystem::path TemporarySiblingPath(const std::filesystem::path& path) {
  static std::atomic<uint64_t> counter{0};
  const std::string name = "." + path.filename().string() + ".tmp." +
                           std::to_string(::getpid()) + "." + std::to_string(counter++);
  return path.parent_path() / name;
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes) {
  std::error_code error;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), error);
  const std::filesystem::path temporary = TemporarySiblingPath(path);
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw InputError(path.string(), "", "cannot open the file for writing");
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    stream.close();
    if (!stream) {
      std::filesystem::remove(temporary, error);
      throw InputError(path.string(), "", "cannot write the file (disk full?)");
    }
  }
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw InputError(path.string(), "", "cannot move the finished file into place");
  }
}

void WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<uchar> buffer;
  bool encoded = false;
  try {
    encoded = cv::imencode(path.extension().string(), image, buffer);
  } catch (const cv::Exception& exception) {
    encoded = false;
  }
  if (!encoded) throw InputError(path.string(), "", "cannot encode the image in this format");
  WriteFileAtomically(path, std::string(buffer.begin(), buffer.end()));
}

void EnsureWritableFolder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder)) {
    throw InputError(folder.string(), "", "a folder that can be created and written (" +
                                              (error ? error.message() : std::string("not a folder")) + ")");
  }
  const std::filesystem::path probe = TemporarySiblingPath(folder / "write_probe");
  bool written = false;
  {
    std::ofstream stream(probe, std::ios::binary | std::ios::trunc);
    stream << "probe";
    stream.close();
    written = static_cast<bool>(stream);
  }
  std::filesystem::remove(probe, error);
  if (!written) throw InputError(folder.string(), "", "a folder that can be written (read-only or full?)");
}

std::string ReadFileToString(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(path.string(), "", "cannot open the file (missing or unreadable)");
  std::ostringstream content;
  content << stream.rdbuf();
  return content.str();
}

}  // namespace rrbench
