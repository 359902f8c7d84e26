// `--shard K/N` on generate, track and eval: the shards' union, joined by `--merge`, is byte for
// byte one unsharded run (track: except its wall times), for N = 1, 2, 3; a shard killed at any
// moment and rerun resumes to the same bytes; a merge with a shard missing is one line, exit 2.
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dataset/core/atomic_file.h"
#include "dataset/core/json_io.h"
#include "support/run_command.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

// Four 8-frame videos of 96 x 72 pixels in three families, five episodes: generated in a second.
const fs::path kTinyPreset = fs::path(RRBENCH_TEST_DATA_DIR) / "scenes" / "shard" / "shard.json";

/// Every regular file under `root` (relative path -> bytes), leaving out `skip_dir` folders.
std::map<std::string, std::string> TreeBytes(const fs::path& root, const std::string& skip_dir = "") {
  std::map<std::string, std::string> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && !skip_dir.empty() && name.find(skip_dir) != std::string::npos) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files[fs::relative(it->path(), root).string()] = ReadFileToString(it->path());
  }
  return files;
}

/// Compares two trees file by file (names first, so a failure says which file differs).
void CheckSameTree(const std::map<std::string, std::string>& expected, const std::map<std::string, std::string>& got) {
  std::vector<std::string> expected_names, got_names;
  for (const auto& [name, bytes] : expected) expected_names.push_back(name);
  for (const auto& [name, bytes] : got) got_names.push_back(name);
  REQUIRE(got_names == expected_names);
  for (const auto& [name, bytes] : expected) {
    INFO(name);
    CHECK(got.at(name) == bytes);
  }
}

/// results.jsonl without the wall times (time_s, module_ms), which differ between any two runs.
std::string WithoutTimes(const fs::path& jsonl) {
  std::istringstream lines(ReadFileToString(jsonl));
  std::string line, text;
  while (std::getline(lines, line)) {
    nlohmann::ordered_json entry = nlohmann::ordered_json::parse(line);
    entry.erase("time_s");
    entry.erase("module_ms");
    text += entry.dump() + "\n";
  }
  return text;
}

/// results_bop.csv without its last column (time).
std::string CsvWithoutTimes(const fs::path& csv) {
  std::istringstream lines(ReadFileToString(csv));
  std::string line, text;
  while (std::getline(lines, line)) text += line.substr(0, line.rfind(',')) + "\n";
  return text;
}

/// Lines of `err` that are rrbench's messages (not progress bars): an error is exactly one.
int MessageLines(const std::string& err) {
  std::istringstream lines(err);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) count += line.rfind("rrbench: ", 0) == 0 ? 1 : 0;
  return count;
}

/// Runs `arguments` with `--shard K/N` for every K at once (background processes), then waits.
void RunShardsAtOnce(const std::string& arguments, int count) {
  std::string command;
  for (int k = 0; k < count; ++k) {
    command += "'" RRBENCH_BINARY "' " + arguments + " --shard " + std::to_string(k) + "/" + std::to_string(count) +
               " >/dev/null 2>&1 </dev/null & ";
  }
  command += "wait";
  REQUIRE(std::system(command.c_str()) == 0);
}

void RunKilledAfter(const std::string& arguments, double seconds) {
  const std::string command = "timeout -s KILL " + std::to_string(seconds) + " '" RRBENCH_BINARY "' " + arguments +
                              " >/dev/null 2>&1 </dev/null";
  (void)std::system(command.c_str());
}

/// One unsharded generation of kTinyPreset, made once.
const fs::path& TinyBench() {
  static testing::TemporaryDirectory directory;
  static const fs::path bench = [] {
    const fs::path path = directory / "bench";
    const auto run = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --no-contact-sheets --out " + Quote(path));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    return path;
  }();
  return bench;
}

const std::string kPoseOnlyConfig =
    R"({"type": "poseonly", "viewpoint_model": {"n_divides": 2, "image_size": 96}})";

TEST_CASE("generate --shard K/N, joined by --merge, is byte-identical to one run", "[shard][generate]") {
  const auto expected = TreeBytes(TinyBench());
  testing::TemporaryDirectory directory;
  const std::string preset = "generate --preset " + Quote(kTinyPreset) + " --no-contact-sheets";
  SECTION("N = 1, 2, 3 shards at once") {
    for (int count = 1; count <= 3; ++count) {
      INFO("N = " << count);
      const fs::path out = directory / ("bench" + std::to_string(count));
      RunShardsAtOnce(preset + " --out " + Quote(out), count);
      CHECK_FALSE(fs::exists(out / "benchmark.json"));  // written by the merge only
      const auto merged = RunRrbench(preset + " --out " + Quote(out) + " --merge");
      INFO(merged.err);
      REQUIRE(merged.exit_code == 0);
      CheckSameTree(expected, TreeBytes(out));
    }
  }

  SECTION("a killed shard resumes; a merge before every shard is done names the missing videos") {
    const fs::path out = directory / "killed";
    // Shard 0 finishes; shard 1 is killed wherever it is after 0.1 s (before its claim, between
    // frames, in a write, or done: the tiny preset may render in less), then one frame of each of
    // its videos is removed, as a kill between frames leaves it. Its videos are unfinished
    // however far the kill came, and its rerun completes them.
    REQUIRE(RunRrbench(preset + " --out " + Quote(out) + " --shard 0/2").exit_code == 0);
    RunKilledAfter(preset + " --out " + Quote(out) + " --shard 1/2", 0.1);
    for (const auto& family : fs::directory_iterator(out)) {
      if (!family.is_directory()) continue;
      for (const char* scene : {"000001", "000002"}) {  // shard 1's videos (scene ids 1 and 2)
        fs::remove(family.path() / scene / "rgb" / "000004.png");
        fs::remove(family.path() / scene / "scene_gt.json");
      }
    }
    const auto early = RunRrbench(preset + " --out " + Quote(out) + " --merge");
    CHECK(early.exit_code == 2);
    CHECK_THAT(early.err, Catch::Contains("--merge") && Catch::Contains("unfinished"));
    CHECK(MessageLines(early.err) == 1);
    for (int k = 0; k < 2; ++k) {
      const auto shard = RunRrbench(preset + " --out " + Quote(out) + " --shard " + std::to_string(k) + "/2");
      INFO(shard.err);
      REQUIRE(shard.exit_code == 0);
    }
    REQUIRE(RunRrbench(preset + " --out " + Quote(out) + " --merge").exit_code == 0);
    CheckSameTree(expected, TreeBytes(out));
  }

  SECTION("bad shards are one line and exit code 2") {
    for (const char* bad : {"2/2", "1", "x/3"}) {
      const auto run = RunRrbench(preset + " --out " + Quote(directory / "bad") + " --shard " + bad);
      CHECK(run.exit_code == 2);
      CHECK_THAT(run.err, Catch::Contains("--shard"));
      CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    }
  }
}

TEST_CASE("track --shard K/N, joined by --merge, equals one run except its wall times", "[shard][track]") {
  testing::TemporaryDirectory directory;
  const fs::path config = directory / "poseonly.json";
  std::ofstream(config) << kPoseOnlyConfig;
  const std::string track = "track --bench " + Quote(TinyBench()) + " --tracker poseonly --config " + Quote(config) +
                            " --cache " + Quote(directory / "cache");
  const fs::path whole = directory / "whole";
  const auto run = RunRrbench(track + " --out " + Quote(whole));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const std::string expected_jsonl = WithoutTimes(whole / "results.jsonl");
  REQUIRE(std::count(expected_jsonl.begin(), expected_jsonl.end(), '\n') >= 30);  // 5 episodes
  auto check_same = [&](const fs::path& out) {
    CHECK(WithoutTimes(out / "results.jsonl") == expected_jsonl);
    CHECK(CsvWithoutTimes(out / "results_bop.csv") == CsvWithoutTimes(whole / "results_bop.csv"));
    CHECK(ReadFileToString(out / "config.json") == ReadFileToString(whole / "config.json"));
  };
  SECTION("N = 1, 2, 3 shards at once") {
    for (int count = 1; count <= 3; ++count) {
      INFO("N = " << count);
      const fs::path out = directory / ("shards" + std::to_string(count));
      RunShardsAtOnce(track + " --out " + Quote(out), count);
      CHECK_FALSE(fs::exists(out / "results.jsonl"));
      const auto merged = RunRrbench(track + " --out " + Quote(out) + " --merge");
      INFO(merged.err);
      REQUIRE(merged.exit_code == 0);
      check_same(out);
    }
  }

  SECTION("a killed shard resumes, keeping the episodes it finished") {
    const fs::path out = directory / "killed";
    RunKilledAfter(track + " --out " + Quote(out) + " --shard 0/2", 0.6);
    const auto early = RunRrbench(track + " --out " + Quote(out) + " --merge");
    CHECK(early.exit_code == 2);
    CHECK_THAT(early.err, Catch::Contains("missing"));
    CHECK(MessageLines(early.err) == 1);
    for (int k = 0; k < 2; ++k) {
      const auto shard = RunRrbench(track + " --out " + Quote(out) + " --shard " + std::to_string(k) + "/2");
      INFO(shard.err);
      REQUIRE(shard.exit_code == 0);
    }
    // A rerun of a finished shard tracks nothing.
    const auto again = RunRrbench(track + " --out " + Quote(out) + " --shard 0/2");
    CHECK_THAT(again.err, Catch::Contains("tracked 0 episodes"));
    // One episode lost (as if killed before its part was renamed into place) is tracked again.
    fs::path lost;
    for (const auto& entry : fs::directory_iterator(out / "episodes")) {
      if (entry.path().extension() == ".jsonl") lost = entry.path();
    }
    fs::remove(lost);
    CHECK(RunRrbench(track + " --out " + Quote(out) + " --shard 0/2").exit_code == 0);
    CHECK(RunRrbench(track + " --out " + Quote(out) + " --shard 1/2").exit_code == 0);
    CHECK(fs::exists(lost));
    REQUIRE(RunRrbench(track + " --out " + Quote(out) + " --merge").exit_code == 0);
    check_same(out);
  }

  SECTION("shards of another tracker config are refused") {
    const fs::path out = directory / "mixed";
    REQUIRE(RunRrbench(track + " --out " + Quote(out) + " --shard 0/2").exit_code == 0);
    const fs::path other = directory / "other.json";
    std::ofstream(other) << R"({"type": "poseonly", "viewpoint_model": {"n_divides": 1, "image_size": 96}})";
    const auto mixed = RunRrbench("track --bench " + Quote(TinyBench()) + " --tracker poseonly --config " +
                                  Quote(other) + " --out " + Quote(out) + " --shard 1/2");
    CHECK(mixed.exit_code == 2);
    CHECK_THAT(mixed.err, Catch::Contains("tracker.json"));
  }
}

TEST_CASE("eval --shard K/N, joined by --merge, is byte-identical to one evaluation", "[shard][eval]") {
  testing::TemporaryDirectory directory;
  const fs::path config = directory / "poseonly.json";
  std::ofstream(config) << kPoseOnlyConfig;
  const fs::path results = directory / "results";
  REQUIRE(RunRrbench("track --bench " + Quote(TinyBench()) + " --tracker poseonly --config " + Quote(config) +
                     " --out " + Quote(results))
              .exit_code == 0);
  const std::string eval = "eval --bench " + Quote(TinyBench()) + " --results " + Quote(results / "results.jsonl");
  const fs::path whole = directory / "whole";
  const auto run = RunRrbench(eval + " --out " + Quote(whole));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  // eval_config.json records --out, the one file content that names the folder.
  auto tree = [](const fs::path& out) {
    auto files = TreeBytes(out, ".parts");
    nlohmann::json config = nlohmann::json::parse(files.at("eval_config.json"));
    config.erase("out");
    files["eval_config.json"] = config.dump();
    return files;
  };
  const auto expected = tree(whole);
  SECTION("N = 1, 2, 3 shards at once") {
    for (int count = 1; count <= 3; ++count) {
      INFO("N = " << count);
      const fs::path out = directory / ("shards" + std::to_string(count));
      RunShardsAtOnce(eval + " --out " + Quote(out), count);
      CHECK_FALSE(fs::exists(out / "scores.json"));
      const auto merged = RunRrbench(eval + " --out " + Quote(out) + " --merge");
      INFO(merged.err);
      REQUIRE(merged.exit_code == 0);
      CheckSameTree(expected, tree(out));
    }
  }

  SECTION("a lost part is computed again by its shard; the merge names it until then") {
    const fs::path out = directory / "lost";
    RunShardsAtOnce(eval + " --out " + Quote(out), 2);
    fs::path parts;
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.path().extension() == ".parts") parts = entry.path();
    }
    REQUIRE_FALSE(parts.empty());
    fs::path lost;
    for (const auto& entry : fs::directory_iterator(parts)) lost = entry.path();
    fs::remove(lost);
    const auto early = RunRrbench(eval + " --out " + Quote(out) + " --merge");
    CHECK(early.exit_code == 2);
    CHECK_THAT(early.err, Catch::Contains(lost.stem().string()));
    int computed = 0;
    for (int k = 0; k < 2; ++k) {
      const auto shard = RunRrbench(eval + " --out " + Quote(out) + " --shard " + std::to_string(k) + "/2");
      REQUIRE(shard.exit_code == 0);
      if (shard.err.find("(1 computed") != std::string::npos) ++computed;
    }
    CHECK(computed == 1);
    REQUIRE(RunRrbench(eval + " --out " + Quote(out) + " --merge").exit_code == 0);
    CheckSameTree(expected, tree(out));
  }
}

}  // namespace
}  // namespace rrbench
