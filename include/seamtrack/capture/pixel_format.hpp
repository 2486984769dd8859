// V4L2 fourccs of the pixel formats in config::PixelFormat, and their reduction
// to 8-bit luma (what the vision stage works on).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "seamtrack/config/capture_config.hpp"

namespace seamtrack::capture {

using config::PixelFormat;

std::uint32_t fourcc(PixelFormat f) noexcept;
std::optional<PixelFormat> from_fourcc(std::uint32_t fourcc) noexcept;

// Bytes per pixel in the device's format (all four are packed, one plane).
int bytes_per_pixel(PixelFormat f) noexcept;
// True when the 8-bit luma is the device buffer itself.
constexpr bool is_luma8(PixelFormat f) noexcept { return f == PixelFormat::grey; }

// Reduces width x height pixels to 8-bit luma: src rows src_stride bytes apart,
// dst rows dst_stride apart. Y10 keeps bits 9..2, Y16 the high byte, YUYV the Y bytes.
void to_luma8(PixelFormat f, const std::uint8_t* src, std::size_t src_stride, int width, int height,
              std::uint8_t* dst, std::size_t dst_stride) noexcept;

}  // namespace seamtrack::capture
