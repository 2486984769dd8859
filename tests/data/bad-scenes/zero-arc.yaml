# error: {file}:3:50: path.segments[0].arc.angle_deg: '0': an arc must turn (use a line)
joint: {type: flat}
path: {segments: [{arc: {radius: 100, angle_deg: 0}}]}
