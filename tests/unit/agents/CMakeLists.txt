# The agent's loop without DDS: fed events and the time (label unit).
mhm_gtest(agent_loop_test LABEL unit SOURCES agent_loop_test.cpp LIBS mhm_agent TIMEOUT 30)
