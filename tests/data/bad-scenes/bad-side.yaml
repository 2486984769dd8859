# error: {file}:2:32: joint.upper_side: 'middle': expected left or right
joint: {type: lap, upper_side: middle}
