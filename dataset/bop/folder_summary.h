#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace rrbench {

/// What `rrbench info` says of a folder, as JSON (docs/episode_format.md lists the fields):
/// - a scene folder (scene_camera.json): frames, objects and instances, images on disk,
///   episodes and events when episodes.json is there;
/// - a benchmark (benchmark.json): per-family Table I counts taken from the scene folders;
/// - a BOP dataset or split (folders of scene folders, models/): scenes and frames;
/// - a results folder or file (*.csv BOP results, *.jsonl per-frame results): rows, poses, FPS.
/// `kind` is "scene", "benchmark", "dataset", "results". Throws InputError for a folder that is
/// none of these, or for a file in it that does not read.
nlohmann::ordered_json SummarizeFolder(const std::filesystem::path& path);

/// The summary as Markdown, for people.
std::string SummaryToMarkdown(const nlohmann::ordered_json& summary);

}  // namespace rrbench
