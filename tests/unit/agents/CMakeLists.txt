# The agent's loop without DDS: fed events and the time (label unit).
mhm_gtest(agent_loop_test LABEL unit SOURCES agent_loop_test.cpp LIBS mhm_agent TIMEOUT 30)
# The agent's watch of its links to the manager (when it joins again), without DDS.
mhm_gtest(manager_link_watch_test LABEL unit SOURCES manager_link_watch_test.cpp LIBS mhm_agent TIMEOUT 30)
mhm_gtest(state_file_test LABEL unit SOURCES state_file_test.cpp LIBS mhm_agent TIMEOUT 30)
