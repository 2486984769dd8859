# error: {file}:5:7: path.segments[0]: a segment is either {line: LENGTH} or {arc: {radius, angle_deg}}
joint: {type: flat}
path:
  segments:
    - {line: 10, arc: {radius: 100, angle_deg: 10}}
