# error: {file}:3:34: path.segments[0].arc.radius: '5': must be in [20, 100000]
joint: {type: flat}
path: {segments: [{arc: {radius: 5, angle_deg: 30}}]}
