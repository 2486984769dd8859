// seam-render --scene S.yaml --out DIR [--frames N]: renders a frame sequence along
// the scene's seam, writing DIR/frame_NNNNNN.png and DIR/ground_truth.jsonl.
// seam-render measure IMAGE...: stripe statistics of real or rendered frames.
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

#include "seamtrack/common/error.hpp"
#include "seamtrack/sim/ground_truth_json.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/stripe_stats.hpp"

namespace fs = std::filesystem;
using namespace seamtrack;

namespace {

int render(const std::string& scene_path, const std::string& out_dir, int frames, bool centre_line) {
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
    const sim::ImageView view{image.data, image.cols, image.rows, std::ptrdiff_t(image.step)};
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
  }
  std::fprintf(stderr, "seam-render: %d frames of %s into %s (%d without a seam crossing)\n", frames,
               scene_path.c_str(), out_dir.c_str(), failed);
  return failed == frames ? 1 : 0;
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
  std::vector<std::string> images;
  auto* meas = app.add_subcommand("measure", "stripe statistics (FWHM, skew, saturation, speckle, background, ghosts)");
  meas->add_option("images", images, "8-bit grey images")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    if (meas->parsed()) return measure(images);
    if (scene.empty() || out.empty()) {
      std::fprintf(stderr, "seam-render: --scene and --out are required\n%s", app.help().c_str());
      return 2;
    }
    return render(scene, out, frames, !no_centre_line);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seam-render: %s\n", e.what());
    return 1;
  }
}
