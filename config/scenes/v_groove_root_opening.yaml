# V-groove (ISO 9692-1 single V), 60 deg, 10 mm deep, 2 mm root opening, 1.5 mm root face. Clean stripe, straight seam.
name: v_groove_root_opening
seed: 1
frames: 50
joint: {type: v_groove, included_angle_deg: 60, depth: 10, root_gap: 2, root_face: 1.5}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
