# U-groove: 4 mm root radius, walls 10 deg from the vertical, 1.5 mm root face, 12 mm deep. Clean stripe, straight seam.
name: u_groove
seed: 1
frames: 50
joint: {type: u_groove, depth: 12, root_radius: 4, wall_angle_deg: 10, root_face: 1.5, root_gap: 0}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
