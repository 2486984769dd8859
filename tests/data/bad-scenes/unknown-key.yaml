# error: {file}:2:25: joint.depht: unknown key (expected one of: type, included_angle_deg, depth, root_gap, root_face, gap, thickness, height, width, mismatch, half_width, beads, gap_change_per_m, mismatch_change_per_m, bevel_angle_deg, square_side, root_radius, wall_angle_deg, seam_line, backing, web_side, rotation_deg, upper_side, edge)
joint: {type: v_groove, depht: 8}
