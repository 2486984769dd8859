# error: {file}:4:17: capture.pixel_format: 'RGB3': unsupported pixel format; expected GREY, Y10, Y16 or YUYV
capture:
  source: v4l2
  pixel_format: RGB3
