#include "seamtrack/capture/replay_source.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>

#include <linux/videodev2.h>
#include <poll.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "seamtrack/capture/pixel_format.hpp"
#include "seamtrack/common/error.hpp"

namespace seamtrack::capture {

namespace fs = std::filesystem;

bool natural_less(const std::string& a, const std::string& b) noexcept {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the runs as numbers without converting (no overflow): skip
      // leading zeros, then longer is larger, then lexicographic.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      if (int c = a.compare(is, ie - is, b, js, je - js); c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // "01" after "1", to be a strict order
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

ReplaySource::ReplaySource(const config::CaptureConfig& config) : config_(config) {}

ReplaySource::~ReplaySource() { stop(); }

namespace {

// One decoded image (PNG or video frame) into an 8-bit luma plane of w x h.
void store_frame(const cv::Mat& decoded, const std::string& what, std::size_t w, std::size_t h, std::uint8_t* dst) {
  if (std::size_t(decoded.cols) != w || std::size_t(decoded.rows) != h)
    throw DeviceError("replay " + what + ": " + std::to_string(decoded.cols) + "x" + std::to_string(decoded.rows) +
                      ", the capture size is " + std::to_string(w) + "x" + std::to_string(h));
  cv::Mat img;
  if (decoded.channels() == 3) cv::cvtColor(decoded, img, cv::COLOR_BGR2GRAY);
  else if (decoded.channels() == 4) cv::cvtColor(decoded, img, cv::COLOR_BGRA2GRAY);
  else if (decoded.channels() == 1) img = decoded;
  else throw DeviceError("replay " + what + ": " + std::to_string(decoded.channels()) + " channels");
  if (img.depth() == CV_8U) {
    to_luma8(PixelFormat::grey, img.data, img.step[0], img.cols, img.rows, dst, w);
  } else if (img.depth() == CV_16U) {
    // 16-bit images decode to native-endian words: reduce them like a Y16 camera.
    static_assert(std::endian::native == std::endian::little, "Y16 reduction assumes a little-endian host");
    to_luma8(PixelFormat::y16, img.data, img.step[0], img.cols, img.rows, dst, w);
  } else {
    throw DeviceError("replay " + what + ": unsupported bit depth (8 or 16 bits only)");
  }
}

}  // namespace

void ReplaySource::start() {
  if (started_) throw DeviceError("replay " + source_name() + ": already started");
  if (config_.replay.video.empty()) decode_directory();
  else decode_video();
  if (config_.fps > 0) {
    timer_fd_ = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (timer_fd_ < 0) throw DeviceError(std::string("replay: timerfd_create: ") + std::strerror(errno));
    const auto period_ns = static_cast<long>(std::llround(1e9 / config_.fps));
    itimerspec it{};
    it.it_interval.tv_sec = period_ns / 1'000'000'000;
    it.it_interval.tv_nsec = period_ns % 1'000'000'000;
    it.it_value = it.it_interval;
    if (::timerfd_settime(timer_fd_, 0, &it, nullptr) != 0) {
      const int e = errno;
      stop();
      throw DeviceError(std::string("replay: timerfd_settime: ") + std::strerror(e));
    }
  }
  const int slots = std::clamp(config_.buffers, config::kMinCaptureBuffers, config::kMaxCaptureBuffers);
  format_ = StreamFormat{PixelFormat::grey, config_.width, config_.height, config_.width, config_.width,
                         config_.fps, slots};
  slot_out_.fill(false);
  next_frame_ = 0;
  sequence_ = 0;
  permits_ = 0;
  started_ = true;
}

std::string ReplaySource::source_name() const {
  return config_.replay.video.empty() ? config_.replay.dir : config_.replay.video;
}

void ReplaySource::check_budget(std::size_t frames) const {
  const std::uint64_t total = std::uint64_t(frames) * std::uint64_t(config_.width) * std::uint64_t(config_.height);
  if (total > config_.replay.max_bytes)
    throw DeviceError("replay " + source_name() + ": " + std::to_string(frames) + " frames need " +
                      std::to_string(total) + " bytes, more than replay.max_bytes " +
                      std::to_string(config_.replay.max_bytes));
}

void ReplaySource::decode_directory() {
  const std::string& dir = config_.replay.dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw DeviceError("replay " + dir + ": not a directory");
  names_.clear();
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (e.is_regular_file() && ext == ".png") names_.push_back(e.path().filename().string());
  }
  if (ec) throw DeviceError("replay " + dir + ": " + ec.message());
  if (names_.empty()) throw DeviceError("replay " + dir + ": no .png frames");
  std::sort(names_.begin(), names_.end(), natural_less);
  check_budget(names_.size());
  const std::size_t w = std::size_t(config_.width), h = std::size_t(config_.height);
  pixels_.assign(names_.size() * w * h, 0);
  for (std::size_t k = 0; k < names_.size(); ++k) {
    const std::string path = (fs::path(dir) / names_[k]).string();
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
    if (img.empty()) throw DeviceError("replay " + path + ": cannot be read as an image");
    store_frame(img, path, w, h, pixels_.data() + k * w * h);
  }
}

void ReplaySource::decode_video() {
  const std::string& path = config_.replay.video;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw DeviceError("replay " + path + ": not a file");
  cv::VideoCapture video(path, cv::CAP_ANY);
  if (!video.isOpened()) throw DeviceError("replay " + path + ": no OpenCV video backend can open it");
  const std::size_t w = std::size_t(config_.width), h = std::size_t(config_.height);
  names_.clear();
  pixels_.clear();
  const std::string base = fs::path(path).filename().string();
  cv::Mat frame;
  while (video.read(frame) && !frame.empty()) {
    const std::string name = base + "#" + std::to_string(names_.size());
    check_budget(names_.size() + 1);
    pixels_.resize((names_.size() + 1) * w * h);
    store_frame(frame, path + " frame " + std::to_string(names_.size()), w, h, pixels_.data() + names_.size() * w * h);
    names_.push_back(name);
  }
  if (names_.empty()) throw DeviceError("replay " + path + ": no frame could be decoded");
  pixels_.shrink_to_fit();
}

void ReplaySource::stop() noexcept {
  if (timer_fd_ >= 0) ::close(timer_fd_);
  timer_fd_ = -1;
  started_ = false;
}

bool ReplaySource::exhausted() const noexcept { return !config_.replay.loop && next_frame_ >= names_.size(); }

int ReplaySource::free_slot() const noexcept {
  for (int i = 0; i < format_.buffers; ++i)
    if (!slot_out_[std::size_t(i)]) return i;
  return -1;
}

CaptureStatus ReplaySource::wait(std::chrono::milliseconds timeout) noexcept {
  if (!started_) return CaptureStatus::error;
  if (exhausted()) return CaptureStatus::end_of_stream;
  // Like a camera with every buffer held by the application: nothing can arrive.
  const bool can_deliver = free_slot() >= 0;
  if (timer_fd_ < 0 || (can_deliver && permits_ > 0)) {
    if (can_deliver) return CaptureStatus::ok;
    timespec ts{static_cast<time_t>(timeout.count() / 1000), static_cast<long>(timeout.count() % 1000) * 1'000'000};
    while (::nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
    return CaptureStatus::timeout;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{timer_fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::max<long long>(left.count(), 0)));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return CaptureStatus::error;
    if (r == 0) return CaptureStatus::timeout;
    std::uint64_t ticks = 0;
    if (::read(timer_fd_, &ticks, sizeof ticks) == sizeof ticks) permits_ += ticks;
    if (can_deliver) return CaptureStatus::ok;
    if (std::chrono::steady_clock::now() >= deadline) return CaptureStatus::timeout;
  }
}

CaptureStatus ReplaySource::dequeue(FrameView& out) noexcept {
  if (!started_) return CaptureStatus::error;
  if (exhausted()) return CaptureStatus::end_of_stream;
  if (timer_fd_ >= 0) {
    std::uint64_t ticks = 0;
    if (::read(timer_fd_, &ticks, sizeof ticks) == sizeof ticks) permits_ += ticks;
    if (permits_ == 0) return CaptureStatus::again;
  }
  const int slot = free_slot();
  if (slot < 0) return CaptureStatus::again;
  if (timer_fd_ >= 0) --permits_;
  // A consumer that fell behind gets the next frame, not a burst: replay never drops.
  permits_ = std::min<std::uint64_t>(permits_, 1);
  if (next_frame_ >= names_.size()) next_frame_ = 0;  // loop
  const std::size_t frame = next_frame_++;
  const std::size_t plane = std::size_t(format_.width) * std::size_t(format_.height);
  slot_frame_[std::size_t(slot)] = frame;
  slot_out_[std::size_t(slot)] = true;
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  out.index = std::uint32_t(slot);
  out.data = pixels(std::uint32_t(slot));
  out.width = format_.width;
  out.height = format_.height;
  out.stride = format_.width;
  out.bytesused = std::uint32_t(plane);
  out.sequence = sequence_++;
  out.timestamp_ns = std::int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  out.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  ++stats_.frames;
  return CaptureStatus::ok;
}

bool ReplaySource::requeue(std::uint32_t index) noexcept {
  if (!started_ || index >= std::uint32_t(format_.buffers) || !slot_out_[index]) return false;
  slot_out_[index] = false;
  return true;
}

const std::uint8_t* ReplaySource::pixels(std::uint32_t index) const noexcept {
  if (!started_ || index >= std::uint32_t(format_.buffers) || !slot_out_[index]) return nullptr;
  return pixels_.data() + slot_frame_[index] * std::size_t(format_.width) * std::size_t(format_.height);
}

const std::string& ReplaySource::frame_name(std::uint32_t index) const noexcept {
  static const std::string none;
  if (index >= std::uint32_t(format_.buffers) || !slot_out_[index]) return none;
  return names_[slot_frame_[index]];
}

}  // namespace seamtrack::capture
