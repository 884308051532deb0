# The simulated plant in containers (docker-compose 1.29): one service per
# agent process, the manager and a load generator, on a private network,
# over UDP only (shared memory does not cross containers). The image is
# built locally from this project's binaries, nothing is pulled:
#   docker/build-image.sh build            # makes mhm:local
#   docker-compose up -d                   # the default plant (launch/plant.yaml)
#   docker-compose run --rm ctl status     # mhmctl from another container
#   docker-compose down
# MHM_IMAGE, MHM_DOMAIN, MHM_TIME_SCALE and MHM_LOAD (requests per plant minute) can be set in
# the environment. See docs/DEPLOY.md.
version: "2.4"

x-mhm: &mhm
  image: ${MHM_IMAGE:-mhm:local}
  networks: [plant]
  environment:
    MHM_DOMAIN: "${MHM_DOMAIN:-0}"
  init: true
  stop_grace_period: 5s

services:
  manager:
    <<: *mhm
    hostname: manager
    command: ["mhm_manager", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}", "--db", "/data/mhm.db"]
  linear_element_0:
    <<: *mhm
    hostname: linear_element_0
    command: ["mhm_linear_element", "--id", "0", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  linear_element_1:
    <<: *mhm
    hostname: linear_element_1
    command: ["mhm_linear_element", "--id", "1", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  linear_element_2:
    <<: *mhm
    hostname: linear_element_2
    command: ["mhm_linear_element", "--id", "2", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  linear_element_3:
    <<: *mhm
    hostname: linear_element_3
    command: ["mhm_linear_element", "--id", "3", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  linear_element_4:
    <<: *mhm
    hostname: linear_element_4
    command: ["mhm_linear_element", "--id", "4", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  carousel:
    <<: *mhm
    hostname: carousel
    command: ["mhm_carousel", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_0:
    <<: *mhm
    hostname: player_0
    command: ["mhm_player", "--id", "0", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_1:
    <<: *mhm
    hostname: player_1
    command: ["mhm_player", "--id", "1", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_2:
    <<: *mhm
    hostname: player_2
    command: ["mhm_player", "--id", "2", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_3:
    <<: *mhm
    hostname: player_3
    command: ["mhm_player", "--id", "3", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_4:
    <<: *mhm
    hostname: player_4
    command: ["mhm_player", "--id", "4", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_5:
    <<: *mhm
    hostname: player_5
    command: ["mhm_player", "--id", "5", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_6:
    <<: *mhm
    hostname: player_6
    command: ["mhm_player", "--id", "6", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_7:
    <<: *mhm
    hostname: player_7
    command: ["mhm_player", "--id", "7", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_8:
    <<: *mhm
    hostname: player_8
    command: ["mhm_player", "--id", "8", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_9:
    <<: *mhm
    hostname: player_9
    command: ["mhm_player", "--id", "9", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_10:
    <<: *mhm
    hostname: player_10
    command: ["mhm_player", "--id", "10", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_11:
    <<: *mhm
    hostname: player_11
    command: ["mhm_player", "--id", "11", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_12:
    <<: *mhm
    hostname: player_12
    command: ["mhm_player", "--id", "12", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_13:
    <<: *mhm
    hostname: player_13
    command: ["mhm_player", "--id", "13", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  player_14:
    <<: *mhm
    hostname: player_14
    command: ["mhm_player", "--id", "14", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  switching_matrix:
    <<: *mhm
    hostname: switching_matrix
    command: ["mhm_switching_matrix", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}"]
  loadgen:
    <<: *mhm
    hostname: loadgen
    command: ["mhm_loadgen", "--config", "/opt/mhm/plant.yaml", "--transport", "udp", "--time-scale", "${MHM_TIME_SCALE:-50}", "--rate", "${MHM_LOAD:-2}"]
    depends_on: [manager]
  # mhmctl for operators: docker-compose run --rm ctl play --user u --post 1 --disc 5
  ctl:
    <<: *mhm
    entrypoint: ["mhmctl", "--transport", "udp"]
    command: ["status"]
    profiles: [tools]

networks:
  plant:
    driver: bridge   # private to the project; multicast discovery needs its default route
