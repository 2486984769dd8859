# error: {file}:2:45: joint.included_angle_deg: '170': must be in [10, 120]
joint: {type: v_groove, included_angle_deg: 170}
