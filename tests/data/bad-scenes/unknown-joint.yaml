# error: {file}:2:15: joint.type: 'cone': unknown joint type (expected one of: v_groove, u_groove, bevel, butt, fillet, lap, outside_corner, multi_pass, flat, step)
joint: {type: cone}
