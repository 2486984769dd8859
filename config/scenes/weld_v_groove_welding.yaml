# weld_v_groove.yaml with the arc burning: arc light and halo 25 mm behind the
# stripe, spatter, smoke, reflections and realistic optics (ghost, noise).
name: weld_v_groove_welding
seed: 13
frames: 100
joint: {type: v_groove, included_angle_deg: 60, depth: 8}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 300}]}
motion: {speed: 10, fps: 25, start: 40, offset: [0, 4, 0], offset_rpy_deg: [0, 0, 2], lateral_drift: 0.349, taught: straight}
optics: {preset: realistic}
disturbances:
  arc: {behind: 25, intensity: 400, radius: 2, halo_radius: 12, halo_intensity: 60, flicker: 0.3}
  spatter: {count: 12, length_px: 18, intensity: 300}
  smoke: {density: 0.2, veil: 30}
  reflection: {ratio: 0.2}
