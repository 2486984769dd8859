# error: {file}:2:38: joint.square_side: 'left': applies to a bevel joint only
joint: {type: v_groove, square_side: left}
