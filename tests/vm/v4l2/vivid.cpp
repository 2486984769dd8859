#include "vivid.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

namespace vmtest {

namespace {

void check(int r, const std::string& what) {
  if (r < 0) throw std::runtime_error(what + ": " + std::strerror(errno));
}

int open_node(const char* node) {
  const int fd = ::open(node, O_RDWR | O_CLOEXEC);
  check(fd, std::string("open ") + node);
  return fd;
}

struct Fd {
  int fd;
  explicit Fd(const char* node) : fd(open_node(node)) {}
  ~Fd() { ::close(fd); }
};

// First DV timing the node offers (640x480p59 on vivid), applied.
void first_dv_timing(int fd, bool output) {
  v4l2_enum_dv_timings e{};
  e.index = 0;
  check(::ioctl(fd, VIDIOC_ENUM_DV_TIMINGS, &e), output ? "ENUM_DV_TIMINGS out" : "ENUM_DV_TIMINGS cap");
  check(::ioctl(fd, VIDIOC_S_DV_TIMINGS, &e.timings), "S_DV_TIMINGS");
}

}  // namespace

std::uint32_t find_control(int fd, const std::string& name) {
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (name == reinterpret_cast<const char*>(q.name)) return q.id;
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  throw std::runtime_error("vivid has no control '" + name + "'");
}

void set_control(const char* node, const std::string& name, int value) {
  Fd f(node);
  v4l2_control c{};
  c.id = find_control(f.fd, name);
  c.value = value;
  check(::ioctl(f.fd, VIDIOC_S_CTRL, &c), "S_CTRL " + name);
}

int get_control(const char* node, std::uint32_t id) {
  Fd f(node);
  v4l2_control c{};
  c.id = id;
  check(::ioctl(f.fd, VIDIOC_G_CTRL, &c), "G_CTRL");
  return c.value;
}

double frame_rate(const char* node) {
  Fd f(node);
  v4l2_streamparm p{};
  p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  check(::ioctl(f.fd, VIDIOC_G_PARM, &p), "G_PARM");
  const v4l2_fract t = p.parm.capture.timeperframe;
  return t.numerator > 0 && t.denominator > 0 ? double(t.denominator) / double(t.numerator) : 0.0;
}

int prepare_capture_loopback() {
  Fd f(kCaptureNode);
  // The HDMI input ("HDMI 0"): vivid loops output to capture only HDMI to HDMI.
  int hdmi = -1;
  for (std::uint32_t i = 0;; ++i) {
    v4l2_input in{};
    in.index = i;
    if (::ioctl(f.fd, VIDIOC_ENUMINPUT, &in) != 0) break;
    if (std::strncmp(reinterpret_cast<const char*>(in.name), "HDMI", 4) == 0) {
      hdmi = int(i);
      break;
    }
  }
  if (hdmi < 0) throw std::runtime_error("vivid capture has no HDMI input");
  check(::ioctl(f.fd, VIDIOC_S_INPUT, &hdmi), "S_INPUT HDMI");
  first_dv_timing(f.fd, false);
  v4l2_control c{};
  c.id = find_control(f.fd, "Loop Video");
  c.value = 1;
  check(::ioctl(f.fd, VIDIOC_S_CTRL, &c), "S_CTRL Loop Video");
  c.id = find_control(f.fd, "OSD Text Mode");
  c.value = 2;  // nothing drawn over the frame
  check(::ioctl(f.fd, VIDIOC_S_CTRL, &c), "S_CTRL OSD Text Mode");
  return hdmi;
}

OutputStreamer::OutputStreamer(std::uint32_t fourcc, int width, int height, int bytes_per_pixel,
                               std::vector<std::vector<std::uint8_t>> frames)
    : fourcc_(fourcc), width_(width), height_(height), bpp_(bytes_per_pixel), frames_(std::move(frames)) {}

OutputStreamer::~OutputStreamer() { stop(); }

void OutputStreamer::start() {
  fd_ = open_node(kOutputNode);
  int hdmi = -1;
  for (std::uint32_t i = 0;; ++i) {
    v4l2_output o{};
    o.index = i;
    if (::ioctl(fd_, VIDIOC_ENUMOUTPUT, &o) != 0) break;
    if (std::strncmp(reinterpret_cast<const char*>(o.name), "HDMI", 4) == 0) {
      hdmi = int(i);
      break;
    }
  }
  if (hdmi < 0) throw std::runtime_error("vivid output has no HDMI output");
  check(::ioctl(fd_, VIDIOC_S_OUTPUT, &hdmi), "S_OUTPUT HDMI");
  first_dv_timing(fd_, true);
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  f.fmt.pix.width = std::uint32_t(width_);
  f.fmt.pix.height = std::uint32_t(height_);
  f.fmt.pix.pixelformat = fourcc_;
  f.fmt.pix.field = V4L2_FIELD_NONE;
  check(::ioctl(fd_, VIDIOC_S_FMT, &f), "S_FMT output");
  if (f.fmt.pix.width != std::uint32_t(width_) || f.fmt.pix.height != std::uint32_t(height_) ||
      f.fmt.pix.pixelformat != fourcc_ || f.fmt.pix.bytesperline != std::uint32_t(width_ * bpp_))
    throw std::runtime_error("vivid output refused the test format");
  v4l2_requestbuffers req{};
  req.count = 4;
  req.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  req.memory = V4L2_MEMORY_MMAP;
  check(::ioctl(fd_, VIDIOC_REQBUFS, &req), "REQBUFS output");
  const std::size_t size = std::size_t(width_) * std::size_t(height_) * std::size_t(bpp_);
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    check(::ioctl(fd_, VIDIOC_QUERYBUF, &b), "QUERYBUF output");
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) throw std::runtime_error("mmap output");
    maps_.emplace_back(p, b.length);
    const auto& src = frames_[written_ % frames_.size()];
    std::memcpy(p, src.data(), size);
    b.bytesused = std::uint32_t(size);
    check(::ioctl(fd_, VIDIOC_QBUF, &b), "QBUF output");
    ++written_;
  }
  int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  check(::ioctl(fd_, VIDIOC_STREAMON, &type), "STREAMON output");
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void OutputStreamer::run() {
  const std::size_t size = std::size_t(width_) * std::size_t(height_) * std::size_t(bpp_);
  while (running_) {
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, 100) <= 0 || !(p.revents & POLLOUT)) continue;
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    if (::ioctl(fd_, VIDIOC_DQBUF, &b) != 0) continue;
    std::memcpy(maps_[b.index].first, frames_[written_ % frames_.size()].data(), size);
    b.bytesused = std::uint32_t(size);
    if (::ioctl(fd_, VIDIOC_QBUF, &b) == 0) ++written_;
  }
}

void OutputStreamer::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  if (fd_ < 0) return;
  int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  ::ioctl(fd_, VIDIOC_STREAMOFF, &type);
  for (auto& [p, n] : maps_) ::munmap(p, n);
  maps_.clear();
  ::close(fd_);
  fd_ = -1;
}

}  // namespace vmtest
