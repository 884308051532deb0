# mhm plant: the defaults of DESIGN.md section 1 (the paper's library).
# Every key is required in the plant sections (columns .. discs); planner,
# users and housekeeper may be left out and then take the defaults shown.
# An unknown key, a wrong type or a bad value is refused at load with the
# file, the key and the reason. docs/CONFIG.md explains every key.

columns: 5                 # columns standing star-shaped around the carousel (72 deg apart)

column:
  shelves: 100             # shelves per column, one disc each, at levels 0..99 from the bottom
  player_levels: [100, 101, 102]  # level of each of the column's players (3 per column, 15 in all); none on a shelf
  carousel_level: -1       # level where the gripper meets the carousel (below the lowest shelf)

gripper:                   # the linear element of each column; holds one disc
  v_max_m_s: 1.0           # top speed, m/s
  a_max_m_s2: 2.0          # acceleration and braking, m/s^2
  shelf_pitch_m: 0.025     # distance between two levels, m (25 mm)
  pick_s: 1.5              # time to take a disc from a shelf, tray or slot, s
  place_s: 1.5             # time to put a disc down, s

carousel:                  # one carousel at the bottom, moves discs between columns
  slots: 10                # disc slots around it
  v_max_deg_s: 90.0        # top angular speed, deg/s
  a_max_deg_s2: 180.0      # angular acceleration and braking, deg/s^2

player:
  load_s: 2.0              # time to draw in and read a disc, s
  eject_s: 2.0             # time to stop and push the disc out onto the tray, s

matrix:                    # the switching matrix between listening posts and players
  connect_s: 0.2           # time to connect or disconnect a post and a player, s

posts: 30                  # listening posts (a user sits at one)
discs: 480                 # discs in the library, numbered 0..479; at most columns * shelves

planner:
  policy: spt_aging        # high-level planner policy: fifo (baseline), spt (the paper's greedy), spt_aging (spt that ages: the measured best)
  timeout_factor: 3.0      # an action is missing after timeout_factor * estimate + timeout_margin_s (>= 1)
  timeout_margin_s: 2.0    # added to every action timeout, s

users:
  default_priority: 1.0    # priority factor of a new user; multiplies estimates, lower is served sooner
  max_active_requests: 2   # accepted, not yet ended requests per user
  max_requests_per_window: 10  # requests per user within window_s
  window_s: 600.0          # window of the request-rate limit, s
  disqualify_s: 900.0      # how long an over-requesting user is refused, s

housekeeper:
  enabled: true            # reorganise the library when a column is idle
  half_life_h: 6.0         # half-life of the decayed per-disc request statistics, h
  idle_delay_s: 5.0        # a column must be idle this long before housekeeping starts, s
  hysteresis: 0.25         # relative gain a housekeeping move must bring (0.25 = 25 %)

hints:                     # browsing hints (mhm/hint): fetch a disc ahead while its column is idle
  enabled: true            # false: hints are accepted and counted, never acted on
  horizon_s: 60.0          # a hint not followed by a request for its disc within this is wrong, s
  max_per_user_per_min: 12 # more hints than this from one user in a minute are a flood: refused
  reserve_players: 1       # free players a column keeps for real requests (fewer: no prefetch)
  max_load: 0.5            # from this estimated gripper load of a column on, its hints are ignored
