#pragma once
// The plant as a docker-compose 1.29 file (mhm_launch --compose FILE): the
// same processes mhm_launch starts (plant_processes), one service each, plus
// the dashboard with its port published on the host's loopback and mhmctl as
// a tool. Each service that keeps state has a named volume of its own at
// /state (the manager's store, each device's record), so `docker-compose
// down` then `up` finds the library as it was; `down -v` forgets it.

#include <string>

#include "mhm/core/config.hpp"

namespace mhm::launch {

// `plant_file` as the user gave it: bind-mounted read-only into every
// container (a relative path is relative to the compose file's folder).
// `pki_dir` (launch/make-pki.sh's, likewise): a secured plant, every
// process with --security and its identity; empty: unsecured.
std::string compose_file(const core::PlantConfig& cfg, const std::string& plant_file, const std::string& pki_dir = {});

}  // namespace mhm::launch
