# error: {file}:2:15: joint.type: 'cone': unknown joint type (expected one of: v_groove, butt, lap, fillet, multi_pass, flat, step)
joint: {type: cone}
