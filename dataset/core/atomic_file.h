#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace rrbench {

/// Writes `bytes` to `path` through a temporary file in the same folder that is renamed into
/// place, so an interrupted run never leaves a file that looks complete. Creates missing parent
/// folders. Throws InputError naming the path when the file cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

/// Encodes `image` in the format of the path's extension (.png, .jpg, .exr is not handled here)
/// and writes it atomically. Throws InputError when encoding or writing fails.
void WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image);

/// The whole content of a file; throws InputError naming the path when it cannot be read.
std::string ReadFileToString(const std::filesystem::path& path);

/// Creates `folder` (and its parents) when missing and checks that a file can be written in it
/// (a probe file, removed at once), so that a command fails before any work with one line:
/// throws InputError(`folder`, "", "a folder that can be created and written ...") otherwise
/// (a read-only or full file system, a regular file in the way).
void EnsureWritableFolder(const std::filesystem::path& folder);

/// A temporary sibling name for `path` that is unique within this process
/// (`.<name>.tmp.<pid>.<n>`), for writers that build a file or folder before renaming it.
std::filesystem::path TemporarySiblingPath(const std::filesystem::path& path);

}  // namespace rrbench
