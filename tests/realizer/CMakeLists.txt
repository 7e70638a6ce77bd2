# Realizer suite (issue 3). The public BML test scripts are read in place from the shared folder.
dubravka_test(realizer_tests
  SOURCES
    sync_ref_test.cpp
    parser_test.cpp
    planner_test.cpp
    shared_scripts_test.cpp
    realactor_test.cpp
    realizer_test.cpp
    description_test.cpp
    cross_block_test.cpp
    body_conflict_test.cpp
    block_conflict_test.cpp
    chunking_test.cpp
    interrupt_behaviour_test.cpp
    cli_test.cpp
  DEPS dubravka_realizer)

# cli_test.cpp runs the `dubravka bml` command itself.
add_dependencies(realizer_tests dubravka)

target_compile_definitions(realizer_tests PRIVATE
  DUBRAVKA_SHARED_BML="${DUBRAVKA_SHARED_DIR}/bml"
  DUBRAVKA_SHARED_SEED="${DUBRAVKA_SHARED_DIR}/seed")

# The speech (issue 5) and motion (issue 4) parts have their own suites in subfolders.
foreach(part speech motion)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
