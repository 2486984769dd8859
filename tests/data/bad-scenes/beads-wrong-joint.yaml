# error: {file}:2:32: joint.beads: beads apply to a multi_pass joint only
joint: {type: v_groove, beads: {fill: 2}}
