# A larger plant than the paper's: 8 columns of 200 shelves, 2 players each.
# It exists to prove nothing about the plant is hard-coded (tests load it).
# Keys as in plant.yaml and docs/CONFIG.md.

columns: 8                 # columns around the carousel (45 deg apart)

column:
  shelves: 200             # shelves per column, levels 0..199 from the bottom
  player_levels: [200, 201]  # 2 players per column, 16 in all, just above the top shelf
  carousel_level: -1       # gripper meets the carousel below the lowest shelf

gripper:
  v_max_m_s: 1.0           # m/s
  a_max_m_s2: 2.0          # m/s^2
  shelf_pitch_m: 0.025     # m
  pick_s: 1.5              # s
  place_s: 1.5             # s

carousel:
  slots: 16                # slots
  v_max_deg_s: 90.0        # deg/s
  a_max_deg_s2: 180.0      # deg/s^2

player:
  load_s: 2.0              # s
  eject_s: 2.0             # s

matrix:
  connect_s: 0.2           # s

posts: 40                  # listening posts
discs: 1400                # of 1600 shelves, so every column keeps free shelves

planner:
  policy: spt              # fifo | spt | spt_aging

# users and housekeeper: defaults (see docs/CONFIG.md)
