# The dashboard in a real browser against a running plant (label integration;
# skipped without chromium, chromedriver or python3-selenium).
if(TARGET mhm_dashboard AND TARGET mhm_launch)
  add_test(NAME dashboard_browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_browser_test.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(dashboard_browser PROPERTIES LABELS integration TIMEOUT 240 SKIP_RETURN_CODE 77
    RESOURCE_LOCK mhm_whole_plant)
endif()
