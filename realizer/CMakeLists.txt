# realizer: BML 1.0 (and RealActor dialect) parsing, planning, scheduling and feedback (issue 3).
# Motion (issue 4) and speech synthesis (issue 5) plug in through the interfaces in include/.
dubravka_module(dubravka_realizer
  SOURCES
    src/sync_ref.cpp
    src/xml_names.cpp
    src/bml_parser.cpp
    src/bml_behaviour_content.cpp
    src/realactor_dialect.cpp
    src/speech_timing.cpp
    src/behaviour_model.cpp
    src/planner.cpp
    src/planner_relations.cpp
    src/block_conflicts.cpp
    src/feedback.cpp
    src/realizer.cpp
    src/realizer_control.cpp
    src/realizer_conflicts.cpp
  PUBLIC_DEPS dubravka_core
  PRIVATE_DEPS pugixml::pugixml)

# Speech (issue 5) and motion (issue 4) add their sources to this same target from their own folders.
foreach(part speech motion)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
