# Square butt joint, closed: the plates touch, a 0.3 mm dark line, no height change. Clean stripe, straight seam.
name: butt_closed
seed: 1
frames: 50
joint: {type: butt, gap: 0, thickness: 6, seam_line: {width: 0.3, albedo: 0.12}}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
