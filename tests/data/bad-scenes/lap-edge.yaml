# error: {file}:2:64: joint.edge.radius: '2': applies to a rounded edge only
joint: {type: lap, thickness: 3, edge: {type: sheared, radius: 2}}
