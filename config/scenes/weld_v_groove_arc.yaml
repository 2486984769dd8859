# Closed-loop weld on a curved seam: the V-groove of weld_v_groove.yaml runs 80 mm
# straight, then turns left on a 250 mm radius; the taught path is the straight
# line of weld_v_groove.yaml (4 mm off at the start, 2 deg), so it falls away
# from the seam along the arc.
name: weld_v_groove_arc
seed: 12
frames: 100
joint: {type: v_groove, included_angle_deg: 60, depth: 8}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 80}, {arc: {radius: 250, angle_deg: 30}}, {line: 100}]}
motion: {speed: 10, fps: 25, start: 40, offset: [0, 4, 0], offset_rpy_deg: [0, 0, 2], lateral_drift: 0.349, taught: straight}
optics: {fwhm_px: 3.0, peak: 200}
