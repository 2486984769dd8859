# error: {file}:2:8: joint: the rounded root does not fit under the plate top (need depth - root_face >= root_radius (1 - sin wall_angle))
joint: {type: u_groove, depth: 3, root_face: 1, root_radius: 6, wall_angle_deg: 0}
