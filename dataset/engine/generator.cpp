#include "dataset/engine/generator.h"

#include <chrono>
#include <cinttypes>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace fs = std::filesystem;
namespace {

constexpr const char* kRecordFolder = ".rrbench_frames";
/// Part of every frame's signature, so that resuming never keeps frames of another output:
/// bump it whenever the same scene description renders to other bytes (renderer, sensor
/// models, image writers).
constexpr int kRecordVersion = 2;  // 2: drones on minimum-snap trajectories
// tests/data/generator_golden.json records the bytes of a tiny scene at this version: a change
// of those bytes without a bump here fails generator_test ("golden digest").

/// FNV-1a over everything that determines the output bytes.
class Signature {
 public:
  void Add(const void* data, size_t size) {
    const auto* bytes = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < size; ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001B3ULL;
  }
  void Add(double value) { Add(&value, sizeof value); }
  void Add(int64_t value) { Add(&value, sizeof value); }
  void Add(const std::string& text) {
    Add(static_cast<int64_t>(text.size()));
    Add(text.data(), text.size());
  }
  void Add(const Eigen::Vector3d& v) { Add(v.data(), 3 * sizeof(double)); }
  void Add(const Rigid3d& pose) {
    Add(pose.rotation.data(), 9 * sizeof(double));
    Add(pose.translation);
  }
  void Add(const Material& m) {
    Add(m.albedo);
    Add(static_cast<int64_t>(m.use_vertex_colors) * 2 + m.use_mesh_texture);
    Add(m.specular);
    Add(m.shininess);
    const ProceduralTexture& p = m.procedural;
    Add(static_cast<int64_t>(p.kind));
    Add(p.color_a);
    Add(p.color_b);
    Add(p.period);
    Add(static_cast<int64_t>(p.axis));
    Add(p.label_centre_z);
    Add(p.label_height);
    Add(static_cast<int64_t>(p.pattern_seed));
  }
  std::string Hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016" PRIx64, hash_);
    return text;
  }

 private:
  uint64_t hash_ = 0xCBF29CE484222325ULL;
};

std::string DescriptionSignature(const SceneDescription& d) {
  Signature s;
  s.Add(static_cast<int64_t>(kRecordVersion));
  for (const Mesh& mesh : d.meshes) {
    for (const auto& v : mesh.vertices) s.Add(v);
    for (const auto& t : mesh.triangles) s.Add(t.data(), 3 * sizeof(int));
    for (const auto& n : mesh.normals) s.Add(n);
    for (const auto& c : mesh.colors) s.Add(c);
    for (const auto& uv : mesh.uvs) s.Add(uv.data(), 2 * sizeof(double));
    if (!mesh.texture.empty()) {
      const cv::Mat texture = mesh.texture.isContinuous() ? mesh.texture : mesh.texture.clone();
      s.Add(static_cast<int64_t>(texture.rows * 65536 + texture.cols));
      s.Add(texture.data, texture.total() * texture.elemSize());
    }
    s.Add(std::string("|mesh"));
  }
  for (const SceneObject& object : d.objects) {
    s.Add(static_cast<int64_t>(object.mesh));
    s.Add(static_cast<int64_t>(object.obj_id));
    s.Add(object.material);
    for (const Rigid3d& pose : object.world_from_obj) s.Add(pose);
    s.Add(std::string("|object"));
  }
  const Intrinsics& k = d.intrinsics;
  for (double value : {k.fx, k.fy, k.cx, k.cy}) s.Add(value);
  s.Add(static_cast<int64_t>(k.width * 65536 + k.height));
  for (const Rigid3d& pose : d.world_from_cam) s.Add(pose);
  s.Add(d.frame_rate_hz);
  for (const DirectionalLight& light : d.lighting_in_world.lights) {
    s.Add(light.direction_in_cam);
    s.Add(light.color);
  }
  s.Add(d.lighting_in_world.ambient);
  s.Add(d.lighting_in_world.background);
  s.Add(static_cast<int64_t>(d.shadows));
  s.Add(d.sensor.ToJson().dump());
  s.Add(static_cast<int64_t>(d.seed));
  s.Add(d.depth_scale);
  s.Add(static_cast<int64_t>(d.depth_format));
  s.Add(static_cast<int64_t>(d.first_image_id));
  s.Add(d.visibility_delta_m);
  return s.Hex();
}

fs::path RecordPath(const fs::path& scene_dir, int image_id) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.json", image_id);
  return scene_dir / kRecordFolder / name;
}

nlohmann::json InfoToJson(const GtInfo& info) {
  nlohmann::json json = info.extra;
  json["bbox_obj"] = info.bbox_obj;
  json["bbox_visib"] = info.bbox_visib;
  json["px_count_all"] = info.px_count_all;
  json["px_count_valid"] = info.px_count_valid;
  json["px_count_visib"] = info.px_count_visib;
  return json;
}

GtInfo InfoFromJson(const nlohmann::json& json) {
  GtInfo info;
  info.bbox_obj = json.at("bbox_obj").get<std::array<int, 4>>();
  info.bbox_visib = json.at("bbox_visib").get<std::array<int, 4>>();
  info.px_count_all = json.at("px_count_all").get<int>();
  info.px_count_valid = json.at("px_count_valid").get<int>();
  info.px_count_visib = json.at("px_count_visib").get<int>();
  info.visib_fract = info.px_count_all > 0
                         ? static_cast<double>(info.px_count_visib) / info.px_count_all
                         : 0.0;
  info.extra["px_count_in_image"] = json.at("px_count_in_image").get<int>();
  return info;
}

/// The gt_info of a complete frame from an earlier run, or nothing.
std::optional<std::vector<GtInfo>> ReadCompleteFrame(const fs::path& scene_dir, int image_id,
                                                     int gt_count, const std::string& signature,
                                                     const std::string& depth_extension) {
  const fs::path record = RecordPath(scene_dir, image_id);
  if (!fs::exists(record)) return std::nullopt;
  try {
    const nlohmann::json json = ReadJsonFile(record);  // the nesting limit of every JSON file
    if (json.at("signature").get<std::string>() != signature) return std::nullopt;
    const nlohmann::json& list = json.at("gt_info");
    if (static_cast<int>(list.size()) != gt_count) return std::nullopt;
    if (!fs::exists(BopImagePath(scene_dir, "rgb", image_id)) ||
        !fs::exists(BopImagePath(scene_dir, "depth", image_id, -1, depth_extension))) {
      return std::nullopt;
    }
    std::vector<GtInfo> infos;
    for (int gt = 0; gt < gt_count; ++gt) {
      if (!fs::exists(BopImagePath(scene_dir, "mask", image_id, gt)) ||
          !fs::exists(BopImagePath(scene_dir, "mask_visib", image_id, gt))) {
        return std::nullopt;
      }
      infos.push_back(InfoFromJson(list.at(gt)));
    }
    return infos;
  } catch (const std::exception&) {
    return std::nullopt;  // a damaged record: render the frame again
  }
}

void RemoveStaleTemporaries(const fs::path& scene_dir) {
  std::error_code error;
  if (!fs::exists(scene_dir, error)) return;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(scene_dir, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (it->is_regular_file(error) && !name.empty() && name[0] == '.' &&
        name.find(".tmp.") != std::string::npos) {
      stale.push_back(it->path());
    }
  }
  for (const fs::path& path : stale) fs::remove(path, error);
}

/// What the writer thread needs of one rendered frame.
struct FrameJob {
  int image_id = 0;
  cv::Mat bgr, depth;
  std::vector<cv::Mat> masks, masks_visib;
  std::vector<GtInfo> infos;
};

/// A writer thread behind a bounded queue; the first error is rethrown by Push or Finish.
class FrameWriter {
 public:
  FrameWriter(fs::path scene_dir, const SceneDescription& description, std::string signature,
              size_t capacity)
      : scene_dir_(std::move(scene_dir)),
        description_(description),
        signature_(std::move(signature)),
        capacity_(std::max<size_t>(capacity, 1)),
        thread_([this] { Run(); }) {}
  ~FrameWriter() {
    if (thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        closed_ = true;
      }
      changed_.notify_all();
      thread_.join();
    }
  }
  void Push(FrameJob job) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return queue_.size() < capacity_ || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(std::move(job));
    changed_.notify_all();
  }
  void Finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    changed_.notify_all();
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Run() {
    while (true) {
      FrameJob job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return !queue_.empty() || closed_; });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      changed_.notify_all();
      try {
        Write(job);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        queue_.clear();
        changed_.notify_all();
        return;
      }
    }
  }
  void Write(const FrameJob& job) const {
    WriteRgb(scene_dir_, job.image_id, job.bgr);
    WriteDepth(scene_dir_, job.image_id, job.depth, description_.depth_scale,
               description_.depth_format);
    for (size_t gt = 0; gt < job.masks.size(); ++gt) {
      WriteMask(scene_dir_, job.image_id, static_cast<int>(gt), false, job.masks[gt]);
      WriteMask(scene_dir_, job.image_id, static_cast<int>(gt), true, job.masks_visib[gt]);
    }
    nlohmann::json record = {{"signature", signature_}, {"gt_info", nlohmann::json::array()}};
    for (const GtInfo& info : job.infos) record["gt_info"].push_back(InfoToJson(info));
    WriteFileAtomically(RecordPath(scene_dir_, job.image_id), record.dump(1) + "\n");
  }

  fs::path scene_dir_;
  const SceneDescription& description_;
  std::string signature_;
  size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<FrameJob> queue_;
  bool closed_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

Rigid3d PoseAt(const std::vector<Rigid3d>& poses, double frame_rate_hz, double t) {
  return poses.size() == 1 ? poses[0] : InterpolatePose(poses, frame_rate_hz, t);
}

}  // namespace

void SceneDescription::Check() const {
  const std::string source = "scene description";
  if (world_from_cam.empty()) throw InputError(source, "world_from_cam", "expected at least one frame");
  if (!mesh_names.empty() && mesh_names.size() != meshes.size()) {
    throw InputError(source, "mesh_names", "expected one name per mesh");
  }
  for (size_t i = 0; i < meshes.size(); ++i) {
    meshes[i].Check(mesh_names.empty() ? "mesh " + std::to_string(i) : mesh_names[i]);
  }
  for (size_t i = 0; i < objects.size(); ++i) {
    const SceneObject& object = objects[i];
    const std::string field = "objects[" + std::to_string(i) + "]";
    if (object.mesh < 0 || object.mesh >= static_cast<int>(meshes.size())) {
      throw InputError(source, field + ".mesh", "expected a mesh index below " + std::to_string(meshes.size()));
    }
    if (object.world_from_obj.size() != 1 && object.world_from_obj.size() != world_from_cam.size()) {
      throw InputError(source, field + ".world_from_obj", "expected 1 pose or one per frame (" +
                                                              std::to_string(world_from_cam.size()) + ")");
    }
    for (const Rigid3d& pose : object.world_from_obj) {
      if (!IsRotation(pose.rotation, 1e-6) || !pose.translation.allFinite()) {
        throw InputError(source, field + ".world_from_obj", "expected rigid transforms");
      }
    }
    object.material.Check(source + ": " + field + ".material");
  }
  for (const Rigid3d& pose : world_from_cam) {
    if (!IsRotation(pose.rotation, 1e-6) || !pose.translation.allFinite()) {
      throw InputError(source, "world_from_cam", "expected rigid transforms");
    }
  }
  intrinsics.Check(source, "intrinsics");
  if (!(frame_rate_hz > 0.0)) throw InputError(source, "frame_rate_hz", "expected a positive rate");
  if (!(depth_scale > 0.0)) throw InputError(source, "depth_scale", "expected a positive scale");
  if (first_image_id < 0) throw InputError(source, "first_image_id", "expected an id >= 0");
  sensor.Check(source + ": sensor");
}

int GeneratorRecordVersion() { return kRecordVersion; }

Rigid3d InterpolatePose(const std::vector<Rigid3d>& poses, double frame_rate_hz, double t) {
  const double position = t * frame_rate_hz;
  if (poses.size() == 1 || position <= 0.0) return poses.front();
  const double last = static_cast<double>(poses.size() - 1);
  if (position >= last) return poses.back();
  const size_t index = static_cast<size_t>(std::floor(position));
  const double fraction = position - static_cast<double>(index);
  if (fraction == 0.0) return poses[index];
  const Rigid3d& a = poses[index];
  const Rigid3d& b = poses[index + 1];
  const Eigen::Quaterniond qa(a.rotation), qb(b.rotation);
  return Rigid3d(qa.slerp(fraction, qb).toRotationMatrix(),
                 (1.0 - fraction) * a.translation + fraction * b.translation);
}

namespace {

/// Adds the description's meshes and objects to `scene` (instance i = object i); returns the
/// indices of the objects with obj_id > 0, in ground-truth order.
std::vector<int> AddToScene(const SceneDescription& description, EmbreeScene& scene) {
  std::vector<int> mesh_handles;
  for (size_t i = 0; i < description.meshes.size(); ++i) {
    mesh_handles.push_back(scene.AddMesh(
        description.meshes[i],
        description.mesh_names.empty() ? "mesh " + std::to_string(i) : description.mesh_names[i]));
  }
  std::vector<int> gt_objects;
  for (size_t i = 0; i < description.objects.size(); ++i) {
    const SceneObject& object = description.objects[i];
    scene.AddInstance(mesh_handles[object.mesh], object.obj_id, object.material);
    if (object.obj_id > 0) gt_objects.push_back(static_cast<int>(i));
  }
  return gt_objects;
}

/// Motion blur and rolling shutter: the exposure around frame time `t` averaged over sub-frame
/// time samples, each band of rows at its own readout time, instances moved for each by
/// `place(time)` (which returns the lights of that time). Adds the rays cast to `ray_count`.
/// `rgb_at_t` is the full frame already rendered at time t: a sample at exactly t over all rows
/// (the middle one of an odd sample count, without rolling shutter) reuses it, the same floats
/// as rendering it again.
cv::Mat ExposeRgb(const Renderer& renderer, const SceneDescription& description,
                  const std::function<Lighting(double)>& place, double t, const cv::Mat& rgb_at_t,
                  int64_t* ray_count) {
  const Intrinsics& intrinsics = description.intrinsics;
  const RgbParameters& rgb_parameters = description.sensor.rgb;
  const int blur_samples = rgb_parameters.exposure_s > 0.0 ? rgb_parameters.motion_blur_samples : 1;
  const int bands = rgb_parameters.rolling_shutter_row_s > 0.0 ? rgb_parameters.rolling_shutter_bands : 1;
  cv::Mat rgb(intrinsics.height, intrinsics.width, CV_32FC3, cv::Scalar::all(0));
  RenderOptions pass;
  pass.shadows = description.shadows;
  pass.object_masks = false;
  for (int sample = 0; sample < blur_samples; ++sample) {
    const double offset = blur_samples > 1
                              ? ((sample + 0.5) / blur_samples - 0.5) * rgb_parameters.exposure_s
                              : 0.0;
    for (int band = 0; band < bands; ++band) {
      pass.row_begin = band * intrinsics.height / bands;
      pass.row_end = (band + 1) * intrinsics.height / bands;
      const double centre_row = 0.5 * (pass.row_begin + pass.row_end - 1);
      const double readout =
          rgb_parameters.rolling_shutter_row_s * (centre_row - 0.5 * (intrinsics.height - 1));
      if (bands == 1 && offset == 0.0 && readout == 0.0) {
        rgb += rgb_at_t;
        continue;
      }
      const RenderOutput partial = renderer.Render(intrinsics, place(t + offset + readout), pass);
      *ray_count += partial.ray_count;
      const cv::Range rows(pass.row_begin, pass.row_end);
      rgb.rowRange(rows) += partial.rgb.rowRange(rows);
    }
  }
  rgb /= static_cast<double>(blur_samples);
  return rgb;
}

}  // namespace

GeneratorReport GenerateScene(const SceneDescription& description, const fs::path& scene_dir,
                              const GeneratorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  description.Check();
  const std::string signature = DescriptionSignature(description);
  const std::string depth_extension =
      description.depth_format == DepthFormat::kExr32 ? ".exr" : ".png";
  fs::create_directories(scene_dir);
  RemoveStaleTemporaries(scene_dir);

  EmbreeSceneOptions scene_options;
  scene_options.thread_count = options.render_threads;
  EmbreeScene scene(scene_options);
  const std::vector<int> gt_objects = AddToScene(description, scene);
  RendererOptions renderer_options;
  renderer_options.thread_count = options.render_threads;
  const Renderer renderer(scene, renderer_options);
  const double rate = description.frame_rate_hz;
  const Intrinsics& intrinsics = description.intrinsics;

  // Poses and lights of the scene at time t: instance poses cam_from_obj, lights in the camera.
  auto place = [&](double t) {
    const Rigid3d cam_from_world = PoseAt(description.world_from_cam, rate, t).Inverse();
    for (size_t i = 0; i < description.objects.size(); ++i) {
      scene.SetPose(static_cast<int>(i),
                    cam_from_world * PoseAt(description.objects[i].world_from_obj, rate, t));
    }
    scene.Commit();
    Lighting lighting = description.lighting_in_world;
    for (DirectionalLight& light : lighting.lights) {
      light.direction_in_cam = cam_from_world.rotation * light.direction_in_cam;
    }
    return lighting;
  };

  BopScene bop;
  GeneratorReport report;
  std::optional<FrameWriter> writer;
  writer.emplace(scene_dir, description, signature, static_cast<size_t>(options.queue_capacity));
  const RgbParameters& rgb_parameters = description.sensor.rgb;
  const int blur_samples = rgb_parameters.exposure_s > 0.0 ? rgb_parameters.motion_blur_samples : 1;
  const int bands = rgb_parameters.rolling_shutter_row_s > 0.0 ? rgb_parameters.rolling_shutter_bands : 1;
  bool stopped = false;
  for (int frame = 0; frame < description.frame_count(); ++frame) {
    const int image_id = description.first_image_id + frame;
    const double t = frame / rate;
    const Rigid3d cam_from_world = description.world_from_cam[frame].Inverse();
    CameraInfo camera;
    camera.intrinsics = intrinsics;
    camera.depth_scale = description.depth_scale;
    camera.cam_from_world = cam_from_world;
    bop.cameras[image_id] = camera;
    std::vector<GtPose>& poses = bop.gt[image_id];
    for (int object : gt_objects) {
      GtPose pose;
      pose.obj_id = description.objects[object].obj_id;
      pose.cam_from_obj = cam_from_world * PoseAt(description.objects[object].world_from_obj, rate, t);
      poses.push_back(pose);
    }
    if (auto done = ReadCompleteFrame(scene_dir, image_id, static_cast<int>(gt_objects.size()),
                                      signature, depth_extension)) {
      bop.gt_info[image_id] = *done;
      ++report.frames_skipped;
      if (options.on_frame) options.on_frame();
      continue;
    }
    if (options.max_new_frames >= 0 && report.frames_rendered >= options.max_new_frames) {
      stopped = true;
      break;
    }
    // Ground truth, depth and the sharp image at the frame time.
    const Lighting lighting = place(t);
    RenderOptions render_options;
    render_options.shadows = description.shadows;
    render_options.visibility_delta_m = description.visibility_delta_m;
    RenderOutput render = renderer.Render(intrinsics, lighting, render_options);
    report.ray_count += render.ray_count;
    const cv::Mat rgb = blur_samples > 1 || bands > 1
                            ? ExposeRgb(renderer, description, place, t, render.rgb, &report.ray_count)
                            : render.rgb;
    FrameJob job;
    job.image_id = image_id;
    const uint64_t frame_seed = DeriveSeed(description.seed, static_cast<uint64_t>(image_id));
    job.depth = SimulateDepth(description.sensor, render, intrinsics, DeriveSeed(frame_seed, 0));
    job.bgr = SimulateRgb(rgb_parameters, rgb, DeriveSeed(frame_seed, 1));
    RecountValidPixels(render.objects, job.depth);
    std::vector<GtInfo>& infos = bop.gt_info[image_id];
    for (ObjectRender& object : render.objects) {
      object.info.extra["px_count_in_image"] = object.px_count_in_image;
      infos.push_back(object.info);
      job.masks.push_back(object.mask);
      job.masks_visib.push_back(object.mask_visib);
    }
    job.infos = infos;
    writer->Push(std::move(job));
    ++report.frames_rendered;
    if (options.on_frame) options.on_frame();
  }
  writer->Finish();
  writer.reset();
  if (!stopped) {
    WriteBopSceneJson(bop, scene_dir);
    report.complete = true;
  }
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace rrbench
