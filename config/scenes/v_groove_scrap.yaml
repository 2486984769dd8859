# V-groove with a piece of scrap lying in the seam at s = 40..46 mm (the gross error of
# the chapter's experiment): the tracker must reject those frames. 2.5 frames per mm.
name: v_groove_scrap
seed: 3
frames: 75
joint: {type: v_groove, included_angle_deg: 60, depth: 8}
path: {segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 35}
optics: {fwhm_px: 3.0, peak: 200}
disturbances:
  scrap: {at: 40, length: 6, width: 4, height: 3, lateral: 0.5}
