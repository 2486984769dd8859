// seam-render --scene S.yaml --out DIR [--frames N]: renders a frame sequence along
// the scene's seam, writing DIR/frame_NNNNNN.png and DIR/ground_truth.jsonl.
// seam-render --random N --seed S --out DIR [--start K] [--clean] [--joint TYPE]: N random
// scenes (indices K..K+N-1 of set S), one frame each, with the draw in each JSON line.
// seam-render measure IMAGE...: stripe statistics of real or rendered frames.
// seam-render montage --out OUT.png [--scale S] [--columns N] [--minimum] IMAGE...: a contact
// sheet (or, with --minimum, the pixel-wise minimum of the images: the chapter's (20)).
// --annotate marks the ground-truth features in a colour copy of each frame.
// GCC 12 reports a false null dereference inside CLI11's string splitting.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seamtrack/common/error.hpp"
#include "seamtrack/sim/ground_truth_json.hpp"
#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/stripe_stats.hpp"

namespace fs = std::filesystem;
using namespace seamtrack;

namespace {

// Ground truth drawn over a frame: centre line (green), features (red), seam point (yellow).
void annotate(const cv::Mat& grey, const sim::GroundTruth& gt, const fs::path& file) {
  cv::Mat c;
  cv::cvtColor(grey, c, cv::COLOR_GRAY2BGR);
  for (std::size_t u = 0; u < gt.centre_v.size(); u += 4)
    if (!std::isnan(gt.centre_v[u])) cv::circle(c, {int(u), int(std::lround(gt.centre_v[u]))}, 0, {0, 200, 0}, -1);
  for (const auto& f : gt.features)
    if (f.defined)
      cv::drawMarker(c, {int(std::lround(f.pixel.x())), int(std::lround(f.pixel.y()))}, {0, 0, 255}, cv::MARKER_CROSS,
                     12, 1);
  if (gt.seam_point.defined)
    cv::circle(c, {int(std::lround(gt.seam_point.pixel.x())), int(std::lround(gt.seam_point.pixel.y()))}, 7,
               {0, 255, 255}, 1);
  if (!cv::imwrite(file.string(), c)) throw Error("seam-render: cannot write " + file.string());
}

int montage(const std::string& out, double scale, int columns, bool minimum, const std::vector<std::string>& images) {
  std::vector<cv::Mat> tiles, rows;
  cv::Mat low;
  for (const auto& path : images) {
    // Colour tiles (annotated frames) keep their colour; a minimum is taken on grey.
    cv::Mat m = cv::imread(path, minimum ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (m.empty()) throw Error("seam-render montage: cannot read " + path);
    if (minimum) {
      if (!low.empty() && low.size() != m.size()) throw Error("seam-render montage: " + path + " differs in size");
      low = low.empty() ? m : cv::min(low, m);
      continue;
    }
    cv::Mat s;
    cv::resize(m, s, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::copyMakeBorder(s, s, 2, 2, 2, 2, cv::BORDER_CONSTANT, cv::Scalar(128, 128, 128));
    if (!tiles.empty() && s.size() != tiles[0].size()) throw Error("seam-render montage: " + path + " differs in size");
    tiles.push_back(s);
  }
  cv::Mat sheet;
  if (minimum) {
    cv::resize(low, sheet, cv::Size(), scale, scale, cv::INTER_AREA);
  } else {
    while (tiles.size() % std::size_t(columns)) tiles.push_back(cv::Mat::zeros(tiles[0].size(), CV_8UC3));
    for (std::size_t i = 0; i < tiles.size(); i += std::size_t(columns)) {
      cv::Mat r;
      cv::hconcat(std::vector<cv::Mat>(tiles.begin() + std::ptrdiff_t(i), tiles.begin() + std::ptrdiff_t(i) + columns),
                  r);
      rows.push_back(r);
    }
    cv::vconcat(rows, sheet);
  }
  // A sheet of grey tiles stays grey (a third of the size).
  if (!minimum) {
    cv::Mat ch[3];
    cv::split(sheet, ch);
    if (cv::countNonZero(ch[0] != ch[1]) == 0 && cv::countNonZero(ch[1] != ch[2]) == 0) sheet = ch[0];
  }
  if (!cv::imwrite(out, sheet, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw Error("seam-render montage: cannot write " + out);
  return 0;
}

int render(const std::string& scene_path, const std::string& out_dir, int frames, bool centre_line, bool marks) {
  sim::Renderer renderer(sim::load_scene(scene_path));
  for (const auto& note : renderer.scene().notes) std::fprintf(stderr, "seam-render: note: %s\n", note.c_str());
  if (frames <= 0) frames = renderer.scene().frames;
  fs::create_directories(out_dir);
  std::ofstream jsonl(fs::path(out_dir) / "ground_truth.jsonl");
  if (!jsonl) throw Error("seam-render: cannot write " + (fs::path(out_dir) / "ground_truth.jsonl").string());
  cv::Mat image(renderer.height(), renderer.width(), CV_8UC1);
  sim::GroundTruth gt = renderer.make_ground_truth();
  int failed = 0;
  for (int k = 0; k < frames; ++k) {
    const common::MutableImageView view{image.data, image.cols, image.rows, std::ptrdiff_t(image.step)};
    const auto status = renderer.render_frame(std::uint64_t(k), view, gt);
    if (status != sim::RenderStatus::ok) {
      ++failed;
      std::fprintf(stderr, "seam-render: frame %d: %s\n", k, std::string(sim::to_string(status)).c_str());
    }
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    nlohmann::json j = sim::to_json(gt, status, centre_line);
    j["image"] = name;
    if (!cv::imwrite((fs::path(out_dir) / name).string(), image))
      throw Error("seam-render: cannot write " + (fs::path(out_dir) / name).string());
    jsonl << j.dump() << '\n';
    if (marks) {
      std::snprintf(name, sizeof name, "frame_%06d_gt.png", k);
      annotate(image, gt, fs::path(out_dir) / name);
    }
  }
  std::fprintf(stderr, "seam-render: %d frames of %s into %s (%d without a seam crossing)\n", frames,
               scene_path.c_str(), out_dir.c_str(), failed);
  return failed == frames ? 1 : 0;
}

struct RandomRun {
  std::uint64_t count = 0, seed = 1, start = 0;
  bool clean = false;
  std::string joint;
};

int render_random(const RandomRun& run, const std::string& out_dir, bool centre_line, bool marks) {
  sim::RandomSceneOptions options;
  options.disturbances = !run.clean;
  if (!run.joint.empty()) {
    for (sim::JointType t : sim::kJointTypes)
      if (run.joint == sim::to_string(t)) options.joint = t;
    if (!options.joint) throw Error("seam-render: --joint: unknown joint type '" + run.joint + "'");
  }
  fs::create_directories(out_dir);
  std::ofstream jsonl(fs::path(out_dir) / "ground_truth.jsonl");
  if (!jsonl) throw Error("seam-render: cannot write " + (fs::path(out_dir) / "ground_truth.jsonl").string());
  int failed = 0;
  cv::Mat image;
  for (std::uint64_t i = run.start; i < run.start + run.count; ++i) {
    const sim::RandomScene rs = sim::draw_random_scene(run.seed, i, options);
    sim::Renderer renderer(rs.scene);
    image.create(renderer.height(), renderer.width(), CV_8UC1);
    sim::GroundTruth gt = renderer.make_ground_truth();
    const common::MutableImageView view{image.data, image.cols, image.rows, std::ptrdiff_t(image.step)};
    const auto status = renderer.render_frame(0, view, gt);
    if (status != sim::RenderStatus::ok) {
      ++failed;
      std::fprintf(stderr, "seam-render: scene %llu: %s\n", static_cast<unsigned long long>(i),
                   std::string(sim::to_string(status)).c_str());
    }
    char name[40];
    std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(i));
    nlohmann::json j = sim::to_json(gt, status, centre_line);
    j["image"] = name;
    j["draw"] = sim::to_json(rs.draw);
    j["scene"] = sim::to_json(rs.scene);
    if (!cv::imwrite((fs::path(out_dir) / name).string(), image))
      throw Error("seam-render: cannot write " + (fs::path(out_dir) / name).string());
    jsonl << j.dump() << '\n';
    if (marks) {
      std::snprintf(name, sizeof name, "frame_%06llu_gt.png", static_cast<unsigned long long>(i));
      annotate(image, gt, fs::path(out_dir) / name);
    }
  }
  std::fprintf(stderr, "seam-render: %llu random scenes of set %llu into %s (%d without a seam crossing)\n",
               static_cast<unsigned long long>(run.count), static_cast<unsigned long long>(run.seed), out_dir.c_str(),
               failed);
  return failed > 0 ? 1 : 0;
}

int measure(const std::vector<std::string>& images) {
  std::printf("%s\n", sim::StripeStats::header().c_str());
  int bad = 0;
  for (const auto& path : images) {
    const cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (m.empty()) {
      std::fprintf(stderr, "seam-render measure: cannot read %s\n", path.c_str());
      ++bad;
      continue;
    }
    const auto st = sim::measure_stripe({m.data, m.cols, m.rows, std::ptrdiff_t(m.step)});
    std::printf("%s\t%s\n", st.row().c_str(), fs::path(path).filename().c_str());
  }
  return bad ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seam-render: laser-stripe frames with exact ground truth"};
  std::string scene, out;
  int frames = 0;
  bool no_centre_line = false;
  app.add_option("--scene", scene, "scene YAML (docs/simulator.md)")->check(CLI::ExistingFile);
  app.add_option("--out", out, "output directory (PNG frames + ground_truth.jsonl)");
  app.add_option("--frames", frames, "frames to render (default: the scene's `frames`)")->check(CLI::Range(1, 1000000));
  app.add_flag("--no-centre-line", no_centre_line, "leave the per-column centre line out of the JSON lines");
  RandomRun random;
  auto* random_opt =
      app.add_option("--random", random.count, "render N random scenes, one frame each (docs/simulator.md)")
          ->check(CLI::Range(1, 10000000));
  app.add_option("--seed", random.seed, "random scenes: the set seed");
  app.add_option("--start", random.start, "random scenes: the first index");
  app.add_flag("--clean", random.clean, "random scenes: no welding disturbances");
  app.add_option("--joint", random.joint, "random scenes: only this joint.type");
  std::vector<std::string> images;
  auto* meas = app.add_subcommand("measure", "stripe statistics (FWHM, skew, saturation, speckle, background, ghosts)");
  meas->add_option("images", images, "8-bit grey images")->required()->check(CLI::ExistingFile);
  bool marks = false;
  app.add_flag("--annotate", marks, "also write frame_NNNNNN_gt.png with the ground truth drawn in");
  std::string sheet;
  double scale = 0.5;
  int columns = 2;
  bool minimum = false;
  std::vector<std::string> tiles;
  auto* mont = app.add_subcommand("montage", "contact sheet of frames, or their pixel-wise minimum (20)");
  mont->add_option("--out", sheet, "output PNG")->required();
  mont->add_option("--scale", scale, "scale of each tile")->check(CLI::Range(0.05, 4.0));
  mont->add_option("--columns", columns, "tiles per row")->check(CLI::Range(1, 16));
  mont->add_flag("--minimum", minimum, "pixel-wise minimum of all images instead of a sheet");
  mont->add_option("images", tiles, "8-bit grey images")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    if (meas->parsed()) return measure(images);
    if (mont->parsed()) return montage(sheet, scale, columns, minimum, tiles);
    if (random_opt->count() > 0) {
      if (out.empty() || !scene.empty()) {
        std::fprintf(stderr, "seam-render: --random needs --out and no --scene\n%s", app.help().c_str());
        return 2;
      }
      return render_random(random, out, !no_centre_line, marks);
    }
    if (scene.empty() || out.empty()) {
      std::fprintf(stderr, "seam-render: --scene and --out are required\n%s", app.help().c_str());
      return 2;
    }
    return render(scene, out, frames, !no_centre_line, marks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seam-render: %s\n", e.what());
    return 1;
  }
}
