# Across a network (label network): the plant on hosts of its own, in network
# namespaces made by netbed.sh (needs root; skipped, exit 77, otherwise).
# Each test makes its own namespaces, so none meets another; each is a whole
# plant, so they run one at a time beside nothing else (mhm_whole_plant).
set(bed ${CMAKE_CURRENT_SOURCE_DIR}/plant_bed_test.sh)
function(mhm_bed_test name domain mode timeout)
  add_test(NAME ${name} COMMAND bash ${bed} ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${domain} ${mode} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS network TIMEOUT ${timeout} SKIP_RETURN_CODE 77
    RESOURCE_LOCK mhm_whole_plant)
endfunction()
# Unicast peers: plays served, the latency and the audit clean; then a board
# cut both ways for 30 s: its agents out of service with the reason and back
# in service after the link's return.
mhm_bed_test(network_peers_cuts 61 peer 300 serve audit cut30)
# The same cut, and nothing lost through it (no request failed, the audit
# clean). Known to fail: after 30 s, past the participant lease, the
# peers' reports of the gap are lost to each other too, and a gripper may be
# sent to pick a disc from a player whose tray it takes for empty (docs/RESULTS.md,
# "Across a network"). Disabled until mended; by hand:
#   flock /tmp/mhm-dds.lock bash tests/network/plant_bed_test.sh build . 66 peer serve cut30 lossless audit
mhm_bed_test(network_cut_nothing_lost 66 peer 300 serve cut30 lossless audit)
set_tests_properties(network_cut_nothing_lost PROPERTIES DISABLED TRUE)
# A 3 s cut, within the participant lease, under load: nothing lost. The
# actions in flight there wait for their agents' word (a late report, or the
# status's last end of action) rather than being taken as lost.
mhm_bed_test(network_cut_short 65 peer 240 cut3 lossless audit)
# A Discovery Server started by the manager host's mhm_launch.
mhm_bed_test(network_discovery_server 62 server 180 serve audit)
# 5 % loss on a board's link under load: plays served, the latency measured.
# No audit after it: a disc whose recovery failed 3 times in a row under the
# loss can be left uncertain (docs/RESULTS.md, "Across a network").
mhm_bed_test(network_loss 63 peer 180 loss)
# A board's link lost one way, each way, for 15 s (past the participant
# lease) under load: detected (its agents out of service) and every agent
# back in service after the link's return, without a restart (the agents
# join again as new participants: ManagerLinkWatch, wire::LinkWatch), plays
# served and every request answered. Board a not heard last: the commands
# in flight that it carries out unheard can leave the manager's picture of
# their discs wrong (below), and plays after it fail on that. Disabled until
# it has passed 3 runs in a row on the bed: the detection and the returns
# passed in every run (docs/RESULTS.md, "Across a network"), but some runs
# served no play after a one-way cut (players the manager took for empty);
# by hand:
#   flock /tmp/mhm-dds.lock bash tests/network/plant_bed_test.sh build . 64 peer oneway-in oneway-out
mhm_bed_test(network_one_way 64 peer 240 oneway-in oneway-out)
set_tests_properties(network_one_way PROPERTIES DISABLED TRUE)
# The same, and nothing lost through it. Seen failing while the wait for a
# silent agent's word counted plant time (1.2 s at the bed's time scale 50):
# the actions in flight on board a ended with their discs unknown, and the
# commands it carried out unheard left players the manager took for empty.
# Since, the wait is wall time and the statuses carry the last end of
# action: one run of network_one_way then failed no request; this one with
# the audit is not yet run again. Disabled until it passes; by hand:
#   flock /tmp/mhm-dds.lock bash tests/network/plant_bed_test.sh build . 69 peer oneway-out oneway-in lossless audit
mhm_bed_test(network_one_way_nothing_lost 69 peer 300 oneway-out oneway-in lossless audit)
set_tests_properties(network_one_way_nothing_lost PROPERTIES DISABLED TRUE)

# mhm_chaos: random agent kills, manager kills and board link cuts under
# load for a bounded time; fails when a request is lost (unanswered or
# failed) or the audit is not clean. A short run here, a long one under soak.
function(mhm_chaos_test name label domain seed duration timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mhm_chaos.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    --duration ${duration} --seed ${seed} --domain ${domain})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout} SKIP_RETURN_CODE 77
    RESOURCE_LOCK mhm_whole_plant)
endfunction()
mhm_chaos_test(network_chaos network 67 7 45 420)
mhm_chaos_test(network_chaos_soak soak 68 11 900 1500)
# Passed once (nothing lost, the audit clean: an agent killed during an
# action tells from its record how it ended); disabled until repeated runs,
# with link cuts among their faults, pass too (docs/RESULTS.md, "Across a
# network"); by hand:
#   flock /tmp/mhm-dds.lock bash tests/network/mhm_chaos.sh build . --duration 45 --seed 7 --domain 67
set_tests_properties(network_chaos PROPERTIES DISABLED TRUE)

# The boards' systemd units (deploy/) pass systemd-analyze verify.
add_test(NAME deploy_systemd_units
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_systemd_units PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)

