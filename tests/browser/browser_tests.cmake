# The studio in a real browser (CTest label `browser`): Debian's headless Chromium driven by playwright-core
# (node_modules from `npm ci` in tests/browser, run by scripts/setup.sh), one CTest entry per test of studio.test.mjs.
# Without node, chromium or node_modules the tests fail (they never skip).
find_program(VISHIST_NODE node)
set(VISHIST_BROWSER_TESTS load edit_updates_histogram brush_goal_search undo_redo save_load_round_trip
    orbit_and_linked_views)
foreach(name ${VISHIST_BROWSER_TESTS})
  add_test(NAME Browser.${name}
    COMMAND ${VISHIST_NODE} --test --test-name-pattern "^${name}$" tests/browser/studio.test.mjs
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(Browser.${name} PROPERTIES LABELS browser TIMEOUT 300
    ENVIRONMENT "VISHIST_BINARY=$<TARGET_FILE:vishist>")
endforeach()
