# The default closed-loop weld (config/sim.yaml): a 60 deg V-groove, 8 mm deep, on a
# straight seam, clean stripe. The taught path (the robot program) is off the true
# seam the way a misplaced part is: it starts 4 mm to the left and runs at 2 deg to
# the seam (lateral drift tan(2 deg) x 10 mm/s), with the tool yawed 2 deg with it.
name: weld_v_groove
seed: 11
frames: 100
joint: {type: v_groove, included_angle_deg: 60, depth: 8}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 300}]}
motion: {speed: 10, fps: 25, start: 40, offset: [0, 4, 0], offset_rpy_deg: [0, 0, 2], lateral_drift: 0.349, taught: straight}
optics: {fwhm_px: 3.0, peak: 200}
