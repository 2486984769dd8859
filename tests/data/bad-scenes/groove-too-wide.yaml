# error: {file}:2:8: joint: the groove is wider than the plates (raise half_width)
joint: {type: v_groove, depth: 30, included_angle_deg: 90, half_width: 20}
