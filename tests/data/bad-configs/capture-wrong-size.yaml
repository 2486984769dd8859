# error: {file}:3:10: capture.width: '1280': must equal the sensor's image width 768
capture:
  width: 1280
